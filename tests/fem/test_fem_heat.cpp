// Verification of the substrate heat solver (HeatSolver<2>) against analytic solutions:
// manufactured solutions with fitted spatial (Q1, Q2) and temporal (backward Euler,
// Crank–Nicolson) rates, a half-space with a surface temperature step and with a constant surface
// flux, two materials brought into contact, and a radiation-cooled slab against a fine 1D
// finite-difference reference. Formulas: docs/verification.md, "Substrate" (Carslaw & Jaeger,
// Conduction of Heat in Solids, 2nd ed., §2.4–2.5 and §2.9 for the two half-spaces).

#include "fem/heat_solver.hpp"
#include "fem_test_plate.hpp"

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

namespace {

using namespace pulvis::fem;
using dealii::Point;
using std::numbers::pi;

/// Least-squares slope of log(y) against log(x).
double fitted_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double       sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

using fixtures::material;

using fixtures::dirichlet;

SubstrateSettings unit_square(unsigned n, unsigned degree) {
  SubstrateSettings s;
  s.materials           = {material("unit", 1.0, 1.0, 1.0)};
  s.mesh.lower          = {0, 0, 0};
  s.mesh.upper          = {1, 1, 0};
  s.mesh.cells          = {n, n, 1};
  s.mesh.material       = "unit";
  s.degree              = degree;
  s.boundaries          = {dirichlet({"x_min", "x_max", "y_min", "y_max"}, 0.0)};
  s.initial_temperature = 0.0;
  return s;
}

/// A 2D column [0, width] × [bottom, top]: a 1D problem in y with insulated sides.
SubstrateSettings column(double width, double bottom, double top, unsigned ny, unsigned degree,
                         const Material& m) {
  SubstrateSettings s;
  s.materials     = {m};
  s.mesh.lower    = {0, bottom, 0};
  s.mesh.upper    = {width, top, 0};
  s.mesh.cells    = {1, ny, 1};
  s.mesh.material = m.name;
  s.degree        = degree;
  return s;
}

// u = sin(πx) sin(πy), steady: q = 2π² k u.
class SineSolution : public dealii::Function<2> {
public:
  double value(const Point<2>& p, unsigned) const override {
    return std::sin(pi * p[0]) * std::sin(pi * p[1]);
  }
};
class SineSource : public dealii::Function<2> {
public:
  double value(const Point<2>& p, unsigned) const override {
    return 2 * pi * pi * std::sin(pi * p[0]) * std::sin(pi * p[1]);
  }
};

// u = (1 + x² + 3y²) e^{−t} lies in Q2 at every t, so the only error is the time error.
// ρc = k = 1: q = u_t − Δu = −(1 + x² + 3y² + 8) e^{−t}.
class DecayingQuadratic : public dealii::Function<2> {
public:
  double value(const Point<2>& p, unsigned) const override {
    return (1 + p[0] * p[0] + 3 * p[1] * p[1]) * std::exp(-this->get_time());
  }
};
class DecayingQuadraticSource : public dealii::Function<2> {
public:
  double value(const Point<2>& p, unsigned) const override {
    return -(9 + p[0] * p[0] + 3 * p[1] * p[1]) * std::exp(-this->get_time());
  }
};

TEST(HeatSolverMms, SpatialRatesQ1AndQ2) {
  for (unsigned degree : {1u, 2u}) {
    std::vector<double> h, err;
    for (unsigned n :
         degree == 1 ? std::vector<unsigned>{4, 8, 16, 32} : std::vector<unsigned>{2, 4, 8, 16}) {
      HeatSolver<2> solver(unit_square(n, degree), MPI_COMM_WORLD);
      solver.set_source(std::make_shared<SineSource>());
      // Steady state by backward Euler with steps far beyond the diffusion time.
      for (int i = 0; i < 3; ++i)
        solver.advance(1e8);
      SineSolution exact;
      h.push_back(1.0 / n);
      err.push_back(solver.l2_error(exact));
    }
    const double rate = fitted_slope(h, err);
    std::cout << "Q" << degree << ": fitted L2 rate " << rate << '\n';
    EXPECT_NEAR(rate, degree + 1.0, 0.15) << "Q" << degree << " L2 rate";
  }
}

TEST(HeatSolverMms, TemporalRatesBackwardEulerAndCrankNicolson) {
  for (double theta : {1.0, 0.5}) {
    std::vector<double> dts, err;
    for (unsigned steps : {4u, 8u, 16u, 32u}) {
      SubstrateSettings s = unit_square(2, 2);
      s.theta             = theta;
      HeatSolver<2> solver(s, MPI_COMM_WORLD);
      auto          exact = std::make_shared<DecayingQuadratic>();
      for (unsigned id = 0; id < 4; ++id)
        solver.set_dirichlet_function(id, exact);
      solver.set_source(std::make_shared<DecayingQuadraticSource>());
      exact->set_time(0);
      solver.set_initial_temperature(*exact);
      const double dt = 1.0 / steps;
      for (unsigned i = 0; i < steps; ++i)
        solver.advance(dt);
      DecayingQuadratic e;
      dts.push_back(dt);
      err.push_back(solver.l2_error(e));
    }
    const double expected = theta == 1.0 ? 1.0 : 2.0;
    std::cout << "theta " << theta << ": fitted temporal rate " << fitted_slope(dts, err) << '\n';
    EXPECT_NEAR(fitted_slope(dts, err), expected, 0.1) << "theta = " << theta;
  }
}

// Plate steel (docs/verification.md, "Substrate"): k = 16, ρ = 8000, c = 500, α = 4e-6 m²/s, e =
// 8000.
const Material kSteel = material("steel", 16.0, 8000.0, 500.0);

TEST(HeatSolverHalfSpace, StepInSurfaceTemperature) {
  const double      depth = 1e-3, width = 1e-5, t_end = 1e-3, dt = 1e-6;
  const double      t_i = 300, t_s = 400;
  SubstrateSettings s   = column(width, -depth, 0.0, 200, 2, kSteel);
  s.initial_temperature = t_i;
  s.boundaries          = {dirichlet({"top"}, t_s)};
  HeatSolver<2> solver(s, MPI_COMM_WORLD);
  const double  alpha = kSteel.diffusivity(), k = kSteel.conductivity;
  while (solver.time() < t_end * (1 - 1e-9))
    solver.advance(dt);

  // Heat into the half-space so far: ∫ k ΔT / √(παt) dt = 2 k ΔT √(t/(πα)), per unit area.
  const double heat_exact = 2 * k * (t_s - t_i) * std::sqrt(t_end / (pi * alpha)) * width;
  const auto&  account    = solver.account();
  EXPECT_NEAR(account.heat_in.dirichlet / heat_exact, 1.0, 0.01);
  // The surface flux of the last step (its mean is the flux near the step's midpoint).
  const double flux_exact = k * (t_s - t_i) / std::sqrt(pi * alpha * (t_end - dt / 2));
  EXPECT_NEAR(account.step_heat_in.dirichlet / (dt * width) / flux_exact, 1.0, 0.01);
  // The profile (T − T_s)/(T_i − T_s) = erf(x/(2√(αt))).
  std::vector<Point<2>> points;
  for (double x : {5e-6, 20e-6, 50e-6, 100e-6, 200e-6})
    points.emplace_back(width / 2, -x);
  const auto temps = solver.point_temperatures(points);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double x     = -points[i][1];
    const double exact = t_s + (t_i - t_s) * std::erf(x / (2 * std::sqrt(alpha * t_end)));
    EXPECT_NEAR(temps[i], exact, 0.01 * (t_s - t_i)) << "x = " << x;
  }
  // Closed form (Carslaw & Jaeger, semi-infinite solid, surface step): erf = 0.1769 at 20 µm, t =
  // 1e-3 s.
  EXPECT_NEAR((temps[1] - t_s) / (t_i - t_s), 0.1769, 0.0018);
  EXPECT_LT(std::abs(account.imbalance), 1e-8 * std::abs(account.stored_change));
}

TEST(HeatSolverHalfSpace, ConstantSurfaceFlux) {
  const double      depth = 1e-3, width = 1e-5, dt = 1e-6, q0 = 1e5;
  SubstrateSettings s   = column(width, -depth, 0.0, 200, 2, kSteel);
  s.initial_temperature = 300;
  BoundaryCondition top;
  top.faces    = {"top"};
  top.flux     = q0;
  s.boundaries = {top};
  HeatSolver<2> solver(s, MPI_COMM_WORLD);
  const double  e = kSteel.effusivity();
  // Surface rise 2 q √(t/π)/e: 0.1410 K at 1e-4 s and 0.4460 K at 1e-3 s (Carslaw & Jaeger,
  // constant surface flux).
  for (double t_check : {1e-4, 1e-3}) {
    while (solver.time() < t_check * (1 - 1e-9))
      solver.advance(dt);
    const double rise  = solver.point_temperatures({Point<2>(width / 2, 0.0)})[0] - 300;
    const double exact = 2 * q0 * std::sqrt(t_check / pi) / e;
    EXPECT_NEAR(rise / exact, 1.0, 0.01) << "t = " << t_check;
  }
  EXPECT_NEAR(solver.account().heat_in.flux, q0 * width * 1e-3, 1e-9 * q0 * width * 1e-3);
  EXPECT_NEAR(solver.account().stored_change / solver.account().heat_in.flux, 1.0, 1e-9);
}

TEST(HeatSolverContact, InterfaceTemperatureIsEffusivityMean) {
  // Powder continuum (k = 0.2, ρc = 2.4e6) at 300 K on steel at 500 K: T_c = 484.06 K.
  Material powder            = material("powder", 0.2, 1200.0, 2000.0);
  powder.initial_temperature = 300;
  Material steel             = kSteel;
  steel.initial_temperature  = 500;
  SubstrateSettings s;
  s.materials     = {steel, powder};
  s.mesh.lower    = {0, -1e-3, 0};
  s.mesh.upper    = {1e-5, 0.2e-3, 0};
  s.mesh.cells    = {1, 600, 1};
  s.mesh.material = "steel";
  s.mesh.blocks   = {MaterialBlock{"powder", {0, 0, 0}, {1, 1, 0}}};
  s.degree        = 2;
  HeatSolver<2> solver(s, MPI_COMM_WORLD);
  const double  ea = powder.effusivity(), eb = steel.effusivity();
  const double  t_c = (ea * 300 + eb * 500) / (ea + eb);
  EXPECT_NEAR(t_c, 484.06, 0.01);
  const Point<2> interface(0.5e-5, 0.0);
  for (int i = 0; i < 100; ++i)
    solver.advance(1e-4);
  const double t_interface = solver.point_temperatures({interface})[0];
  EXPECT_NEAR(t_interface, t_c, 0.01 * (500 - 300));
  EXPECT_NEAR(t_interface, t_c, 0.01 * t_c);
  // Insulated outside: the stored energy does not change.
  EXPECT_LT(std::abs(solver.account().stored_change), 1e-9 * solver.account().stored_energy);
}

/// Vertex-centred 1D finite differences, backward Euler with Newton on the radiating node:
/// the reference for the radiation-cooled slab (insulated at y = 0, radiating at y = L).
std::vector<double> radiating_slab_reference(const Material& m, double length, double t0,
                                             double eps, double t_bg, double t_end, unsigned n,
                                             double dt) {
  const double        h = length / n, rho_c = m.volumetric_heat_capacity(), k = m.conductivity;
  std::vector<double> t(n + 1, t0), a(n + 1), b(n + 1), c(n + 1), r(n + 1), x(n + 1);
  for (double time = 0; time < t_end * (1 - 1e-12); time += dt) {
    const std::vector<double> old = t;
    for (int newton = 0; newton < 20; ++newton) {
      // Residual and Jacobian (tridiagonal) for nodes 0..n with half cells at both ends.
      for (unsigned i = 0; i <= n; ++i) {
        const double vol = (i == 0 || i == n) ? h / 2 : h;
        a[i] = b[i] = c[i] = 0;
        r[i]               = rho_c * vol * (t[i] - old[i]) / dt;
        b[i]               = rho_c * vol / dt;
        if (i > 0) {
          r[i] -= k * (t[i - 1] - t[i]) / h;
          b[i] += k / h;
          a[i] = -k / h;
        }
        if (i < n) {
          r[i] -= k * (t[i + 1] - t[i]) / h;
          b[i] += k / h;
          c[i] = -k / h;
        }
      }
      r[n] -= eps * kStefanBoltzmann * (std::pow(t_bg, 4) - std::pow(t[n], 4));
      b[n] += 4 * eps * kStefanBoltzmann * std::pow(t[n], 3);
      // Thomas algorithm for J δ = −r.
      for (unsigned i = 1; i <= n; ++i) {
        const double w = a[i] / b[i - 1];
        b[i] -= w * c[i - 1];
        r[i] -= w * r[i - 1];
      }
      x[n] = -r[n] / b[n];
      for (unsigned i = n; i-- > 0;)
        x[i] = (-r[i] - c[i] * x[i + 1]) / b[i];
      double change = 0;
      for (unsigned i = 0; i <= n; ++i) {
        t[i] += x[i];
        change = std::max(change, std::abs(x[i]));
      }
      if (change < 1e-10)
        break;
    }
  }
  return t;
}

TEST(HeatSolverRadiation, CooledSlabAgainstOneDimensionalReference) {
  // A ceramic-like slab, Biot number 4εσT³L/k ≈ 0.9, cooled from 1000 K towards 300 K.
  const Material    m      = material("ceramic", 1.0, 2000.0, 1000.0);
  const double      length = 5e-3, t0 = 1000, eps = 0.8, t_bg = 300, t_end = 50;
  SubstrateSettings s   = column(1e-4, 0.0, length, 40, 2, m);
  s.initial_temperature = t0;
  s.theta               = 0.5;
  BoundaryCondition top;
  top.faces                  = {"top"};
  top.emissivity             = eps;
  top.background_temperature = t_bg;
  s.boundaries               = {top};
  HeatSolver<2> solver(s, MPI_COMM_WORLD);
  solver.set_theta(1.0); // two damping steps before Crank–Nicolson
  solver.advance(0.125);
  solver.advance(0.125);
  solver.set_theta(0.5);
  while (solver.time() < t_end * (1 - 1e-9))
    solver.advance(0.25);
  const auto ref = radiating_slab_reference(m, length, t0, eps, t_bg, t_end, 1000, 2e-3);
  const auto fe  = solver.point_temperatures(
       {Point<2>(5e-5, length), Point<2>(5e-5, 0.0), Point<2>(5e-5, length / 2)});
  std::cout << "radiating slab: surface " << fe[0] << " K (1D reference " << ref[1000] << " K)\n";
  EXPECT_NEAR(fe[0], ref[1000], 0.5) << "surface";
  EXPECT_NEAR(fe[1], ref[0], 0.5) << "insulated side";
  EXPECT_NEAR(fe[2], ref[500], 0.5) << "middle";
  EXPECT_LT(fe[0], 900); // it did cool substantially
  const auto& a = solver.account();
  EXPECT_NEAR(a.stored_change / a.heat_in.radiation, 1.0, 1e-6);
}

TEST(HeatSolverRadiation, LargeStepsStayStableAndMonotone) {
  const Material    m   = material("ceramic", 1.0, 2000.0, 1000.0);
  SubstrateSettings s   = column(1e-4, 0.0, 5e-3, 10, 1, m);
  s.initial_temperature = 1000;
  BoundaryCondition top;
  top.faces                  = {"top"};
  top.emissivity             = 1.0;
  top.background_temperature = 300;
  s.boundaries               = {top};
  HeatSolver<2> solver(s, MPI_COMM_WORLD);
  double        previous = 1000;
  // Steps of 10 to 1000 diffusion times (L²/α = 50 s).
  for (double dt : {500.0, 5000.0, 50000.0}) {
    solver.advance(dt);
    const auto stats = solver.temperature_stats();
    EXPECT_GE(stats.min, 300 - 1e-6);
    EXPECT_LE(stats.max, previous + 1e-6);
    previous = stats.max;
    EXPECT_LT(solver.n_newton_iterations(), 25u);
  }
  // Near 300 K radiation is weak (4σT³ ≈ 6 W/(m² K), τ ≈ 1600 s): close to, never below, T_bg.
  EXPECT_LT(solver.temperature_stats().mean, 305);
}

} // namespace

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
