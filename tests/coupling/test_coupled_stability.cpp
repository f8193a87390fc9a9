// Stability of the powder-substrate exchange (docs/coupling.md, "Stability";
// coupling/stability.hpp).
//
// (1) slab_admittance, the substrate side Y_N of the Dirichlet-Neumann factor, against the exact
//     admittance of the semi-infinite P1 chain (backward Euler, cells h, s = rho c h^2/(k dt)):
//       lumped mass:      Y = (k/h) sqrt(s (s + 4)) / 2,
//       consistent mass:  Y = (2 A + B) + (A - B) lambda, A = rho c h/(6 dt), B = k/h, lambda the
//                         root of modulus < 1 of lambda + 1/lambda = 2 (2 A + B)/(B - A),
//     to 1e-9 (a Thomas sweep over 1000 cells: round-off; the slab is 158 decay lengths deep), and
//     the limits of docs/coupling.md, "Stability" with the tolerances of the next term of the
//     expansions: resolved (s -> 0) e/sqrt(dt), relative s/8 (lumped) and s/24 (consistent);
//     under-resolved (s -> inf) rho c h/(2 dt) (lumped, 2/s) and rho c h/(2 sqrt(3) dt)
//     (consistent, 6/s); steady with the far end held k/L (P1 is exact for linear profiles; the
//     mass term is 1e-11); insulated at large dt rho c L/dt tanh(mL)/(mL) (to the next term of the
//     series).
// (2) The scene estimate: a powder of k = 20 W/(m K) on a substrate of rho = 1, c = 1000,
//     k = 2 (macro step 1e-3 s; the contacts conduct with the substrate's k) has the factor
//     Y_D/Y_N >= 1 (2.48), and coupling::load_scene refuses it for the explicit scheme with
//     InputError from resolve_coupling (naming the keys to change); the same scene on steel is
//     stable (factor < 1) and its reversed assignment is not (reversed_factor = 1/factor > 1).
//     The reported numbers are consistent with their definitions: n_c = 0.9069/(pi r^2),
//     C = rho (4/3) pi r^3 c, Y_D = n_c/(1/H + D/C), Y_N = slab_admittance(top material), to 1e-12.
// (3) The explicit exchange in the stable assignment, run directly for 10^4 macro steps (four
//     spheres at 300-360 K on a 2 x 2 x 1 mm steel plate whose bottom is a heater at 450 K):
//     every particle and substrate temperature stays within [300, 450] K at every window (the
//     discrete maximum principle: lumped-mass backward Euler on cubic Q1 cells is an M-matrix, the
//     particles' heat balance is sub-stepped to be monotone, and the exchange moves heat down the
//     temperature difference it sees; 1e-9 K is allowed for the CG residual), and one ledger over
//     both models closes at every window: particles' + substrate's stored change = heater's heat,
//     to 1e-9 of the heat turned over (the substrate's energy account closes to its CG
//     tolerance, the exchange is exact).
// (4) The explicit exchange on the fluffy substrate, run directly (resolve_coupling bypassed): a
//     dense monolayer of 36 spheres (r = 50 um, a = 12.5 um, C = 6.3e-7 J/K, H = 9.1e-5 W/K with
//     the substrate's k = 2) over the cells of a 0.6 x 0.6 x 0.5 mm plate of rho c = 1e3 whose
//     bottom is held. The monolayer is mirror-symmetric in every cell, so a uniform interface
//     error theta is a mode: the particles draw N C (1 - (1 - dt/tau_p)^m) theta over the window
//     (m DEM steps), and the plate answers at the contacts with its response to that joule
//     (measured on the plate alone): the error is multiplied by -rho_1 (2.04; the area estimate
//     of (2) gives 2.48 for this material). The run shows exactly that: T_plate - T_particle
//     alternates in sign and, once the plate's faster modes have died out (from the fifth
//     window), grows by rho_1 per window within 10 %, until the exchange stops with RunError (a
//     plate temperature <= 0). The same monolayer on steel (rho_1 = 0.10): the difference decays
//     without changing sign.
// (5) The implicit exchange on the fluffy case (insulated, spheres at 300 K on a 400 K plate):
//     with Aitken relaxation every window converges to 1e-6 K (iterations reported), the energy
//     of both models is conserved to 1e-10 of C_s x 100 K, and the interface difference settles
//     to a tenth within 20 windows; the explicit scheme on the same case stops with RunError.
#include "coupling_common.hpp"

#include "app/scene/scene.hpp"
#include "coupling/stability.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

using namespace pulvis;
using namespace pulvis::coupling;
using namespace pulvis::app;
using namespace pulvis::coupling::verification;

namespace {

// ------------------------------------------------------------------------------------------------
// (1) slab_admittance.

double chain_lumped(double k, double rho_c, double h, double dt) {
  const double s = rho_c * h * h / (k * dt);
  return k / h * 0.5 * std::sqrt(s * (s + 4));
}
double chain_consistent(double k, double rho_c, double h, double dt) {
  const double a = rho_c * h / (6 * dt), b = k / h;
  const double mu  = (2 * a + b) / (b - a);
  const double lam = mu > 0 ? mu - std::sqrt(mu * mu - 1) : mu + std::sqrt(mu * mu - 1);
  return (2 * a + b) + (a - b) * lam;
}

TEST(CoupledStability, SlabAdmittanceMatchesItsClosedForms) {
  const double k = 16, rho_c = 4e6, h = 1e-5, deep = 1000 * h;
  const double e = std::sqrt(k * rho_c);
  for (double dt : {1e-9, 1e-7, 1e-5, 1e-3}) {
    for (bool held : {true, false}) {
      EXPECT_NEAR(slab_admittance(k, rho_c, h, deep, dt, 1.0, true, held) /
                      chain_lumped(k, rho_c, h, dt),
                  1.0, 1e-9)
          << "lumped, dt = " << dt;
      EXPECT_NEAR(slab_admittance(k, rho_c, h, deep, dt, 1.0, false, held) /
                      chain_consistent(k, rho_c, h, dt),
                  1.0, 1e-9)
          << "consistent, dt = " << dt;
    }
  }
  // Resolved transient, s = 0.025: the effusivity limit.
  {
    const double dt = 1e-3, s = rho_c * h * h / (k * dt);
    const double yl = slab_admittance(k, rho_c, h, deep, dt, 1.0, true, true);
    const double yc = slab_admittance(k, rho_c, h, deep, dt, 1.0, false, true);
    std::printf("  resolved (s = %.3g): Y sqrt(dt)/e - 1 = %.3e lumped, %.3e consistent\n", s,
                yl * std::sqrt(dt) / e - 1, yc * std::sqrt(dt) / e - 1);
    EXPECT_NEAR(yl * std::sqrt(dt) / e, 1.0, 1.5 * s / 8);
    EXPECT_NEAR(yc * std::sqrt(dt) / e, 1.0, 1.5 * s / 24);
  }
  // Under-resolved, s = 25000: the boundary cell's heat capacity.
  {
    const double dt = 1e-9, s = rho_c * h * h / (k * dt);
    const double yl = slab_admittance(k, rho_c, h, deep, dt, 1.0, true, true);
    const double yc = slab_admittance(k, rho_c, h, deep, dt, 1.0, false, true);
    EXPECT_NEAR(yl / (rho_c * h / (2 * dt)), 1.0, 1.5 * 2 / s);
    EXPECT_NEAR(yc / (rho_c * h / (2 * std::sqrt(3.0) * dt)), 1.0, 1.5 * 6 / s);
  }
  // Steady, far end held: k/L.
  {
    const double thickness = 5e-3;
    for (bool lumped : {true, false})
      EXPECT_NEAR(slab_admittance(k, rho_c, h, thickness, 1e12, 1.0, lumped, true) /
                      (k / thickness),
                  1.0, 1e-9);
  }
  // Large dt, insulated: the whole slab's capacity, rho c L/dt, times tanh(mL)/(mL) =
  // 1 - (mL)^2/3 + 2 (mL)^4/15, m = sqrt(rho c/(k dt)) (h m = 1.6e-4: the P1 error is negligible).
  {
    const double thickness = 5e-3, dt = 1e3;
    const double ml2 = rho_c * thickness * thickness / (k * dt);
    for (bool lumped : {true, false})
      EXPECT_NEAR(slab_admittance(k, rho_c, h, thickness, dt, 1.0, lumped, false) /
                      (rho_c * thickness / dt),
                  1.0 - ml2 / 3, 1.5 * 2 * ml2 * ml2 / 15);
  }
}

// ------------------------------------------------------------------------------------------------
// (2) The scene estimate.

std::filesystem::path write_scene() {
  const auto dir = std::filesystem::temp_directory_path() / "pulvis_verification_coupled_stability";
  std::filesystem::create_directories(dir);
  const auto    file = dir / "stability.yaml";
  std::ofstream out(file);
  out << R"(pulvis: 1
title: coupling stability estimate
domain: {lower: [0, 0, 0], upper: [0.6e-3, 0.6e-3, 1.2e-3], periodic: [true, true, false]}
heat: {contact_radius_exponent: 0.3333}
contact: {normal: hertz, damping: restitution}
materials:
  powder: {density: 1000, youngs_modulus: 1.0e6, poisson_ratio: 0.3, friction: 0.3,
           restitution: 0.3, heat_capacity: 1200, thermal_conductivity: 0.24}
  plate:  {density: 7800, youngs_modulus: 2.0e11, poisson_ratio: 0.3, friction: 0.3,
           restitution: 0.3, thermal_conductivity: 16}
particles:
  - name: powder
    material: powder
    region: {lower: [0, 0, 0.05e-3], upper: [0.6e-3, 0.6e-3, 1.1e-3]}
    count: 50
    diameter: {distribution: normal, mean: 50e-6, std: 5e-6, min: 40e-6, max: 60e-6}
    seed: 7
    temperature: 393
walls:
  - {name: plate, type: plane, point: [0, 0, 0], normal: [0, 0, 1], material: plate}
substrate:
  materials:
    base: {conductivity: 16, density: 8000, heat_capacity: 500}
  mesh: {lower: [0, 0, -0.5e-3], upper: [0.6e-3, 0.6e-3, 0], cells: [6, 6, 4], material: base}
  initial_temperature: 430
  boundaries:
    - {faces: [bottom], type: dirichlet, temperature: 430}
    - {faces: [top], type: coupled}
coupling: {wall: plate, macro_step: 1.0e-3}
time: {end: 0.02}
)";
  return file;
}

const std::vector<std::string> kFluffy{
    "materials.powder.thermal_conductivity=20", "substrate.materials.base.conductivity=2",
    "substrate.materials.base.density=1", "substrate.materials.base.heat_capacity=1000"};

/// The reported numbers follow their definitions.
void check_definitions(const Scene& scene) {
  const auto&  s    = scene.stability;
  const double r    = 0.5 * scene.dem.time_step.smallest_diameter;
  const auto&  pm   = scene.dem.settings.materials.at(0);
  const auto&  base = scene.substrate->materials.at(0);
  EXPECT_NEAR(r, 20e-6, 1e-12);
  EXPECT_NEAR(s.contacts_per_area, 0.9069 / (std::numbers::pi * r * r),
              1e-12 * s.contacts_per_area);
  const double cap = pm.density * 4.0 / 3.0 * std::numbers::pi * r * r * r * pm.heat_capacity;
  EXPECT_NEAR(s.particle_capacity, cap, 1e-12 * cap);
  EXPECT_NEAR(s.powder_admittance,
              s.contacts_per_area / (1 / s.contact_conductance + scene.macro_step.seconds() / cap),
              1e-12 * s.powder_admittance);
  const double top_h = fem::substrate_info(*scene.substrate).top_mesh_size;
  EXPECT_NEAR(top_h, 0.1e-3, 1e-12);
  const double yn = slab_admittance(base.conductivity, base.volumetric_heat_capacity(), top_h,
                                    0.5e-3, scene.macro_step.seconds(), 1.0, false, true);
  EXPECT_NEAR(s.substrate_admittance, yn, 1e-12 * yn);
  EXPECT_NEAR(s.factor() * s.reversed_factor(), 1.0, 1e-14);
  EXPECT_NEAR(s.optimal_relaxation(), 1 / (1 + s.factor()), 1e-15);
  const auto again = exchange_stability(scene.dem, scene.coupled_wall, *scene.substrate, top_h,
                                        scene.macro_step.seconds());
  EXPECT_EQ(again.factor(), s.factor());
}

TEST(CoupledStability, EstimateFlagsTheFluffySubstrateAndTheSceneIsRefused) {
  const auto file = write_scene().string();
  // Steel: stable, the reversed assignment unstable.
  const Scene steel = load_scene(file, {}, false);
  ASSERT_TRUE(steel.coupling_resolved);
  EXPECT_EQ(double(steel.macro_step.dem_steps()) * steel.dem.settings.dt,
            steel.macro_step.seconds());
  check_definitions(steel);
  std::printf("  steel:  Y_D = %.4g, Y_N = %.4g W/(m^2 K): factor %.4g, reversed %.4g\n",
              steel.stability.powder_admittance, steel.stability.substrate_admittance,
              steel.stability.factor(), steel.stability.reversed_factor());
  EXPECT_LT(steel.stability.factor(), 1.0);
  EXPECT_GT(steel.stability.reversed_factor(), 1.0);
  // Fluffy: the explicit scheme is refused, naming what to change.
  try {
    (void)load_scene(file, kFluffy, false);
    ADD_FAILURE() << "load_scene accepted an explicit coupling with factor >= 1";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unstable"), std::string::npos) << what;
    EXPECT_NE(what.find("coupling.scheme: implicit"), std::string::npos) << what;
    EXPECT_NE(what.find("coupling.macro_step"), std::string::npos) << what;
  }
  // ... and accepted for the implicit one, with the same estimate.
  auto overrides = kFluffy;
  overrides.push_back("coupling.scheme=implicit");
  const Scene fluffy = load_scene(file, overrides, false);
  check_definitions(fluffy);
  std::printf("  fluffy: Y_D = %.4g, Y_N = %.4g W/(m^2 K): factor %.4g, optimal relaxation %.4g\n",
              fluffy.stability.powder_admittance, fluffy.stability.substrate_admittance,
              fluffy.stability.factor(), fluffy.stability.optimal_relaxation());
  EXPECT_GE(fluffy.stability.factor(), 1.0);
  EXPECT_LT(fluffy.stability.reversed_factor(), 1.0);
}

// ------------------------------------------------------------------------------------------------
// (3) Explicit, stable assignment, 10^4 windows.

TEST(CoupledStability, ExplicitStableCaseKeepsTheMaximumPrincipleFor1e4Windows) {
  PlateCase c;
  c.radius     = 2.5e-4;
  c.overlap    = 1.6e-8; // a = 2 um, H = 6.4e-5 W/K
  c.capacity   = 2.6e-4; // steel sphere: C/H = 4 s
  c.t_particle = {300, 320, 340, 360};
  c.centres_xy = {
      {0.5e-3, 0.5e-3, 0}, {1.5e-3, 0.5e-3, 0}, {0.5e-3, 1.5e-3, 0}, {1.5e-3, 1.5e-3, 0}};
  c.width     = 2e-3;
  c.thickness = 1e-3;
  c.cells_xy  = 2;
  c.cells_z   = 1;   // cubic cells of 1 mm
  c.t_plate   = 450; // and the bottom held there: the heater
  c.lumped    = true;
  c.dem_dt    = 1e-3; // 2 DEM steps per window: 10^4 windows = 20 s = 5 C/H
  Coupled      run(c, {});
  const double lo = 300 - 1e-9, hi = 450 + 1e-9;
  double       t_min = INFINITY, t_max = -INFINITY, worst = 0;
  long         bad = 0;
  for (int w = 1; w <= 10000; ++w) {
    run.window(2);
    double wmin = std::min(run.substrate.min_temperature(), run.t_particle(0));
    double wmax = std::max(run.substrate.max_temperature(), run.t_particle(0));
    for (std::uint32_t k = 1; k < 4; ++k) {
      wmin = std::min(wmin, run.t_particle(k));
      wmax = std::max(wmax, run.t_particle(k));
    }
    t_min = std::min(t_min, wmin);
    t_max = std::max(t_max, wmax);
    if (!(wmin >= lo && wmax <= hi))
      ++bad;
    const auto   acc      = run.substrate.account();
    const double turnover = std::abs(acc.heat_in.dirichlet) + run.solver.heat_ledger().turnover;
    worst                 = std::max(worst,
                                     std::abs(run.particle_change() + acc.stored_change - acc.heat_in.dirichlet) /
                                         turnover);
  }
  std::printf("  10^4 windows: temperatures within [%.6f, %.9f] K, worst ledger imbalance %.2e, "
              "final particles %.3f %.3f %.3f %.3f K\n",
              t_min, t_max, worst, run.t_particle(0), run.t_particle(1), run.t_particle(2),
              run.t_particle(3));
  EXPECT_EQ(bad, 0) << "windows that left [300, 450] K";
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(run.exchange->windows(), 10000);
  EXPECT_EQ(run.exchange->solves(), 10000);
  for (std::uint32_t k = 0; k < 4; ++k)
    EXPECT_GT(run.t_particle(k), 440.0) << "heated by the plate";
}

// ------------------------------------------------------------------------------------------------
// (4), (5) The fluffy substrate, run directly.

PlateCase sphere_on(bool fluffy, double t_p, double t_s, bool held) {
  PlateCase c;
  c.radius     = 50e-6;
  c.overlap    = 3.125e-6; // a = 12.5 um
  c.density    = 1e20;
  c.k_particle = 20;
  c.capacity   = 1000 * 1200 * 4.0 / 3.0 * std::numbers::pi * std::pow(c.radius, 3);
  c.t_particle = {t_p};
  c.width      = 0.6e-3;
  c.thickness  = 0.5e-3;
  c.cells_xy   = 6;
  c.cells_z    = 5;           // cubic cells of 0.1 mm
  for (int j = 0; j < 6; ++j) // a dense monolayer: one sphere over the centre of every cell
    for (int i = 0; i < 6; ++i)
      c.centres_xy.push_back({(i + 0.5) * 1e-4, (j + 0.5) * 1e-4, 0});
  c.t_plate     = t_s;
  c.bottom_held = held;
  c.lumped      = true;
  c.dem_dt      = 1e-4; // 10 DEM steps per 1e-3 s window
  if (fluffy)
    c.k_plate = 2, c.rho_plate = 1, c.c_plate = 1000;
  else
    c.k_plate = 16, c.rho_plate = 8000, c.c_plate = 500;
  return c;
}
constexpr long kPerWindow = 10;

/// rho_1 of (4): the particles' joules per kelvin of interface error over a window (each a lumped
/// C behind H = 4 a k_p k_w / (k_p + k_w), the substrate's k_w), times the plate's answer at the
/// contacts to a joule deposited over one step shared by the contacts (measured on the plate
/// alone). The monolayer is mirror-symmetric in every cell, so this uniform mode is exact.
double single_contact_factor(const PlateCase& c) {
  const auto        settings = substrate_settings(c);
  fem::Substrate    plate(settings, MPI_COMM_WORLD);
  const std::size_t n = c.centres_xy.size();
  std::vector<Vec3> points;
  for (const auto& xy : c.centres_xy)
    points.push_back({xy.x, xy.y, 0});
  plate.deposit(points, std::vector<double>(n, 1.0 / double(n)));
  plate.advance(double(kPerWindow) * c.dem_dt);
  double response = 0;
  for (double t : plate.temperature_at(points))
    response += (t - c.t_plate) / double(n);
  const double a = std::sqrt(c.radius * c.overlap);
  const double h = 4 * a * c.k_particle * c.k_plate / (c.k_particle + c.k_plate);
  return double(n) * c.capacity *
         (1 - std::pow(1 - c.dem_dt * h / c.capacity, double(kPerWindow))) * response;
}

TEST(CoupledStability, ExplicitUnstableCaseGrowsAnOscillationAndTheStableOneDecays) {
  for (bool fluffy : {true, false}) {
    const PlateCase     c   = sphere_on(fluffy, 400, 400.01, true);
    const double        rho = single_contact_factor(c);
    Coupled             run(c, {});
    const double        x = c.centres_xy[0].x; // under sphere 0
    std::vector<double> d{run.t_plate_at(x, x) - run.t_particle()};
    bool                stopped = false;
    for (int w = 1; w <= 40 && !stopped; ++w) {
      try {
        run.window(kPerWindow);
        d.push_back(run.t_plate_at(x, x) - run.t_particle());
      } catch (const RunError& e) {
        std::printf("  window %d stops: %s\n", w, e.what());
        stopped = true;
      }
    }
    std::printf("  %s: rho_1 = %.4f; T_plate - T_particle over the windows:",
                fluffy ? "fluffy" : "steel", rho);
    for (std::size_t k = 0; k < std::min<std::size_t>(d.size(), 8); ++k)
      std::printf(" %+.3e", d[k]);
    std::printf("\n");
    if (fluffy) {
      EXPECT_GT(rho, 1.0);
      EXPECT_TRUE(stopped) << "the exchange detects the blow-up";
      ASSERT_GE(d.size(), 5u);
      for (std::size_t k = 1; k < d.size(); ++k)
        EXPECT_LT(d[k] * d[k - 1], 0.0) << "alternates, window " << k;
      // The first windows mix in the plate's faster modes; from the fifth on the uniform mode
      // dominates and grows by rho_1 per window.
      for (std::size_t k = 5; k < d.size(); ++k)
        EXPECT_NEAR(-d[k] / d[k - 1], rho, 0.1 * rho) << "grows by rho_1, window " << k;
    } else {
      EXPECT_LT(rho, 0.2);
      EXPECT_FALSE(stopped);
      for (std::size_t k = 1; k < d.size(); ++k) {
        EXPECT_GT(d[k], 0.0) << "no sign change, window " << k;
        EXPECT_LT(d[k], d[k - 1]) << "decays, window " << k;
      }
      // The difference then follows the particles' own equilibration, tau_p = C/H = 6.9 ms: the
      // 40 windows (40 ms, 5.8 tau_p, e^-5.8 = 3e-3) bring it below 1 % with a margin of 3.
      EXPECT_LT(d.back(), 1e-2 * d.front());
    }
  }
}

TEST(CoupledStability, ImplicitConvergesOnTheUnstableCaseAndConservesEnergy) {
  const PlateCase c =
      sphere_on(true, 300, 400, false); // insulated: both models' energy is constant
  const double    rho   = single_contact_factor(c);
  const double    c_s   = c.rho_plate * c.c_plate * c.width * c.width * c.thickness;
  const double    scale = c_s * 100;
  const double    x     = c.centres_xy[0].x;
  CouplingOptions o;
  o.scheme     = CouplingScheme::implicit;
  o.relaxation = Relaxation::aitken;
  Coupled run(c, o);
  double  worst = 0, d_first = 0, d_last = 0, s_min_first = 0;
  long    iterations = 0;
  for (int w = 1; w <= 20; ++w) {
    const WindowReport rep = run.window(kPerWindow);
    EXPECT_TRUE(rep.converged) << "window " << w << ": residual " << rep.residual;
    iterations += rep.iterations;
    worst = std::max(
        worst, std::abs(run.particle_change() + run.substrate.account().stored_change) / scale);
    const double d = run.t_plate_at(x, x) - run.t_particle();
    if (w == 1)
      d_first = d, s_min_first = run.substrate.min_temperature();
    d_last = d;
  }
  std::printf(
      "  implicit, aitken: %ld substrate solves in 20 windows (at most %d per window; rho_1 = "
      "%.2f), energy imbalance %.2e of C_s x 100 K, T_plate - T_particle %+.3f K (window 1) "
      "-> %+.3f K (window 20); lowest plate temperature after window 1: %.2f K\n",
      iterations, run.exchange->max_iterations_used(), rho, worst, d_first, d_last, s_min_first);
  EXPECT_EQ(run.exchange->unconverged(), 0);
  EXPECT_LE(run.exchange->max_iterations_used(), o.max_iterations);
  EXPECT_LT(worst, 1e-10);
  EXPECT_LT(std::abs(d_last), 0.1 * std::abs(d_first)) << "the interface difference settles";
  // After the first windows' transient everything is back within the initial range (the first
  // window undershoots, see the note in docs/verification.md: the linear-in-time plate
  // temperature of the implicit scheme is not monotone when the node's own time constant,
  // C_node/H = 6e-5 s here, is far below the macro step).
  EXPECT_GT(run.t_particle(), 300.0);
  EXPECT_LT(run.t_particle(), 400.0);
  EXPECT_GT(run.substrate.min_temperature(), 300.0);
  EXPECT_LT(run.substrate.max_temperature(), 400.0);
  // The explicit scheme on the same case blows up.
  Coupled explicit_run(c, {});
  EXPECT_THROW(
      {
        for (int w = 0; w < 40; ++w)
          explicit_run.window(kPerWindow);
      },
      RunError);
}

} // namespace

int main(int argc, char** argv) {
  pulvis::fem::ParallelSession parallel(argc, argv); // MPI and PETSc for the substrate
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
