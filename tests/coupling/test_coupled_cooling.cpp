// A lumped sphere cooling on a substrate of finite heat capacity, everything insulated
// (docs/verification.md, "Coupled exchange": lumped bodies in contact with the plate as the second
// body), through the explicit and the implicit exchange.
//
// Set-up: a sphere (R = 0.25 mm, C_p = 4e-3 J/K, T_p0 = 500 K, k_p = 16 W/(m K)) held at an
// overlap with contact radius a = 0.1 um on a 2 x 2 x 0.5 mm plate (k = 160 W/(m K), rho c = 4e6
// J/(m^3 K): C_s = 8e-3 J/K, T_s0 = 300 K), no Dirichlet part, no heater, no gas. The contact
// conductance H = 4 a k_p k_w/(k_p + k_w) = 5.8e-6 W/K makes the exchange slow against the plate's
// own diffusion (W^2/alpha = 0.1 s): the plate is practically a lump, and the pair relaxes with
//     tau = C_p C_s / (H (C_p + C_s)) = 458 s
// to T_eq = (C_p T_p0 + C_s T_s0)/(C_p + C_s) = 366.67 K. The plate's discrete point resistance
// (sub-grid closure, test_coupled_sphere) adds R_fe H ~ 1e-4 to 1/H (a/h = 2e-4): negligible here.
// The DEM step is tau/1280 in every run (its forward-Euler error, dt/(2 C_p/H) = 2.6e-4, is the
// same in all runs and cancels in their differences).
//
// Checks and tolerances:
//  (a) energy: C_p (T_p - T_p0) + the substrate's stored change is zero at every window. The
//      exchange moves the same joules out of one model and into the other, and the substrate's
//      stored change equals the deposit up to its CG residual (tolerance 1e-12 relative to the
//      step's first residual, i.e. <= ~1e-12 sqrt(n_dofs) of each window's heat): 1e-10 of the
//      heat to be exchanged, C_p |T_p0 - T_eq|, is allowed (measured ~1e-12).
//  (b) after 20 tau both temperatures (particle, plate min and max) equal T_eq within
//      |T_p0 - T_eq| exp(-20/1.1): the discrete decay is faster than exp(-t/tau) for the explicit
//      scheme (see (c)), the plate's R_fe slows it by 1e-4; 10 % are allowed on the rate.
//  (c) explicit scheme, order in the macro step D. For two lumps exchanging explicitly (the
//      particle integrates with the plate temperature of the window's start, the plate takes the
//      heat), the difference d = T_p - T_s decays per window by g = 1 - (1 + r)(1 - exp(-D/tau_p)),
//      r = C_p/C_s, tau_p = C_p/H, i.e. ln g = -(D/tau)(1 + delta) with
//          delta = (D/(2 tau)) r/(1 + r) + O((D/tau)^2),
//      so to first order T_p(t; D) - T_p(t; D_ref) = -(C_s/(C_p + C_s)) d_0 (t/tau) e^{-t/tau}
//      (D - D_ref)/(2 tau) r/(1 + r). Runs with D = tau/10, tau/20, tau/40 on a 4 x 4 x 1 mesh are
//      compared at t = tau/2, tau and 2 tau with a reference of D_ref = tau/160 on a 8 x 8 x 2
//      mesh. Allowed deviation from the prediction: 0.6 D/tau (the O(D^2) term: 0.4 D/tau in the
//      exact two-lump recursion) plus 3 % (the reference's finer mesh doubles the plate's point
//      resistance: a rate change of 6e-5, 2 % of the smallest error). The observed order from the
//      three runs alone (no reference), log2((T_10 - T_20)/(T_20 - T_40)), is 1 within 0.1.
// Implicit exchange (the particles see the plate temperature interpolated in time between the
// window's ends, iterated to 1e-6 K):
//  (d) converges in at most 5 substrate solves per window, every window (Aitken starting from
//      0.5; the interface factor here is ~1e-3, so the fixed point is contracted by the relaxation
//      alone), and conserves energy as in (a);
//  (e) agrees with the explicit scheme to within the explicit scheme's first-order error: the
//      difference in T_p and in the heat exchanged at t = tau halves with D (ratio 2 within
//      0.15: O(D/tau) terms and the implicit scheme's own smaller error), stays below 1.15 times
//      the first-order prediction of (c) (D_ref = 0), and the heat difference equals C_p times
//      the temperature difference (conservation in both schemes);
//  (f) is the more accurate: in the two-lump limit it is second order (the plate temperatures it
//      interpolates between are exact by conservation), so at D = tau/10 its distance to the
//      two-lump solution is below a tenth of the explicit scheme's.
#include "coupling_common.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace pulvis;
using namespace pulvis::coupling;
using namespace pulvis::coupling::verification;

namespace {

constexpr double kTp0 = 500, kTs0 = 300;
constexpr long   kStepsPerTau = 1280; // DEM steps per tau

PlateCase cooling_case(unsigned n = 4, unsigned nz = 1) {
  PlateCase c;
  c.radius      = 2.5e-4;
  c.overlap     = 4e-11; // a = sqrt(R xi) = 0.1 um
  c.density     = 1e26;  // Hertz period ~ 1e8 s: the overlap moves by < 1e-6 of itself
  c.k_particle  = 16;
  c.k_plate     = 160;
  c.capacity    = 4e-3;
  c.t_particle  = {kTp0};
  c.width       = 2e-3;
  c.thickness   = 0.5e-3;
  c.cells_xy    = n;
  c.cells_z     = nz;
  c.t_plate     = kTs0;
  c.bottom_held = false;
  return c;
}

struct Lumps {
  double h = 0, cp = 0, cs = 0, tau = 0, t_eq = 0;
  /// The two-lump solution T_p(t).
  [[nodiscard]] double exact(double t) const {
    return t_eq + cs / (cp + cs) * (kTp0 - kTs0) * std::exp(-t / tau);
  }
  /// First-order explicit error T_p(t; D) - T_p(t; D_ref), (c).
  [[nodiscard]] double explicit_error(double t, double d, double d_ref) const {
    const double r = cp / cs, x = t / tau;
    return -cs / (cp + cs) * (kTp0 - kTs0) * x * std::exp(-x) * (d - d_ref) / (2 * tau) * r /
           (1 + r);
  }
};
Lumps lumps(const PlateCase& c) {
  Lumps        l;
  const double a = std::sqrt(c.radius * c.overlap);
  l.h            = 4 * a * c.k_particle * c.k_plate / (c.k_particle + c.k_plate);
  l.cp           = c.capacity;
  l.cs           = c.rho_plate * c.c_plate * c.width * c.width * c.thickness;
  l.tau          = l.cp * l.cs / (l.h * (l.cp + l.cs));
  l.t_eq         = (l.cp * kTp0 + l.cs * kTs0) / (l.cp + l.cs);
  return l;
}

struct History {
  std::vector<double> t_p, heat;          // at the sample times
  double              max_imbalance  = 0; // max over windows of |dE_p + dE_s| / (C_p |T_p0 - T_eq|)
  int                 max_iterations = 0;
  long                unconverged    = 0;
  double              t_end = 0, s_min = 0, s_max = 0, t_p_end = 0;
};

/// Runs `windows` macro steps of `per_window` DEM steps; samples at the given DEM step counts.
History run_history(PlateCase c, CouplingOptions o, long per_window, long windows,
                    const std::vector<long>& sample_steps) {
  const Lumps l = lumps(c);
  c.dem_dt      = l.tau / kStepsPerTau;
  Coupled      run(c, o);
  History      out;
  const double scale = l.cp * std::abs(kTp0 - l.t_eq);
  for (long w = 1; w <= windows; ++w) {
    run.window(per_window);
    const double e    = run.particle_change() + run.substrate.account().stored_change;
    out.max_imbalance = std::max(out.max_imbalance, std::abs(e) / scale);
    for (long s : sample_steps)
      if (s == w * per_window) {
        out.t_p.push_back(run.t_particle());
        out.heat.push_back(run.exchange->deposited());
      }
  }
  // The three accounts agree: the substrate received what the particles lost.
  EXPECT_NEAR(run.exchange->deposited(), -run.particle_wall_in(), 1e-12 * scale);
  EXPECT_NEAR(run.substrate.account().heat_in.deposited, run.exchange->deposited(), 1e-12 * scale);
  out.max_iterations = run.exchange->max_iterations_used();
  out.unconverged    = run.exchange->unconverged();
  out.t_end          = run.solver.time();
  out.t_p_end        = run.t_particle();
  out.s_min          = run.substrate.min_temperature();
  out.s_max          = run.substrate.max_temperature();
  return out;
}

const std::vector<long> kSamples{kStepsPerTau / 2, kStepsPerTau, 2 * kStepsPerTau};

TEST(CoupledCooling, EnergyIsConservedAndTheCommonTemperatureIsReached) {
  const PlateCase c = cooling_case();
  const Lumps     l = lumps(c);
  for (auto scheme : {CouplingScheme::explicit_staggered, CouplingScheme::implicit}) {
    CouplingOptions o;
    o.scheme            = scheme;
    const long    per   = kStepsPerTau / 20; // D = tau/20, 400 windows: 20 tau
    const History h     = run_history(c, o, per, 20 * kStepsPerTau / per, {});
    const double  bound = std::abs(kTp0 - l.t_eq) * std::exp(-h.t_end / (1.1 * l.tau));
    std::printf("  %s: t = %.2f tau, max energy imbalance %.2e, T_p - T_eq = %.3e K, plate "
                "[%.3e, %.3e] K (bound %.1e K)\n",
                to_string(scheme), h.t_end / l.tau, h.max_imbalance, h.t_p_end - l.t_eq,
                h.s_min - l.t_eq, h.s_max - l.t_eq, bound);
    EXPECT_LT(h.max_imbalance, 1e-10);
    EXPECT_NEAR(h.t_p_end, l.t_eq, bound);
    EXPECT_NEAR(h.s_min, l.t_eq, bound);
    EXPECT_NEAR(h.s_max, l.t_eq, bound);
    EXPECT_EQ(h.unconverged, 0);
  }
}

struct Runs {
  History ref, e10, e20, e40, i10, i20, i40;
};
const Runs& runs() {
  static const Runs r = [] {
    CouplingOptions ex, im;
    im.scheme         = CouplingScheme::implicit;
    const PlateCase c = cooling_case();
    Runs            out;
    out.ref = run_history(cooling_case(8, 2), ex, kStepsPerTau / 160, 320, kSamples);
    out.e10 = run_history(c, ex, kStepsPerTau / 10, 20, kSamples);
    out.e20 = run_history(c, ex, kStepsPerTau / 20, 40, kSamples);
    out.e40 = run_history(c, ex, kStepsPerTau / 40, 80, kSamples);
    out.i10 = run_history(c, im, kStepsPerTau / 10, 20, kSamples);
    out.i20 = run_history(c, im, kStepsPerTau / 20, 40, kSamples);
    out.i40 = run_history(c, im, kStepsPerTau / 40, 80, kSamples);
    return out;
  }();
  return r;
}

TEST(CoupledCooling, ExplicitHistoryConvergesAtFirstOrderInTheMacroStep) {
  const Lumps  l     = lumps(cooling_case());
  const Runs&  r     = runs();
  const double d_ref = l.tau / 160;
  for (std::size_t k = 0; k < kSamples.size(); ++k) {
    const double t = l.tau * double(kSamples[k]) / kStepsPerTau;
    for (auto [h, div] : {std::pair{&r.e10, 10}, {&r.e20, 20}, {&r.e40, 40}}) {
      const double d    = l.tau / div;
      const double err  = h->t_p[k] - r.ref.t_p[k];
      const double pred = l.explicit_error(t, d, d_ref);
      std::printf("  explicit D = tau/%d, t = %.1f tau: T_p - T_ref = %+.5f K, predicted %+.5f K, "
                  "ratio %.4f\n",
                  div, t / l.tau, err, pred, err / pred);
      EXPECT_NEAR(err / pred, 1.0, 0.6 * d / l.tau + 0.03);
    }
    const double order = std::log2((r.e10.t_p[k] - r.e20.t_p[k]) / (r.e20.t_p[k] - r.e40.t_p[k]));
    std::printf("  observed order at t = %.1f tau: %.4f\n", t / l.tau, order);
    EXPECT_NEAR(order, 1.0, 0.1);
  }
  EXPECT_LT(r.ref.max_imbalance, 1e-10);
}

TEST(CoupledCooling, ImplicitConvergesAndAgreesWithExplicitToFirstOrder) {
  const Lumps l = lumps(cooling_case());
  const Runs& r = runs();
  for (const History* h : {&r.i10, &r.i20, &r.i40}) {
    EXPECT_LE(h->max_iterations, 5);
    EXPECT_EQ(h->unconverged, 0);
    EXPECT_LT(h->max_imbalance, 1e-10);
  }
  std::printf("  implicit: at most %d, %d, %d substrate solves per window (D = tau/10, /20, /40)\n",
              r.i10.max_iterations, r.i20.max_iterations, r.i40.max_iterations);
  const std::size_t k       = 1; // t = tau
  const double      t       = l.tau;
  double            dt_prev = 0, dq_prev = 0;
  for (auto [pe, pi, div] :
       {std::tuple{&r.e10, &r.i10, 10}, {&r.e20, &r.i20, 20}, {&r.e40, &r.i40, 40}}) {
    const double d    = l.tau / div;
    const double dt   = pi->t_p[k] - pe->t_p[k];
    const double dq   = pe->heat[k] - pi->heat[k];
    const double pred = -l.explicit_error(t, d, 0);
    std::printf("  D = tau/%d: T_implicit - T_explicit = %+.5f K (first-order bound %.5f K), heat "
                "difference %+.4e J\n",
                div, dt, pred, dq);
    EXPECT_GT(dt, 0.0);
    EXPECT_LT(dt, 1.15 * pred);
    EXPECT_NEAR(dq, l.cp * dt, 1e-9 * l.cp * std::abs(kTp0 - l.t_eq));
    if (dt_prev != 0) {
      std::printf("    halving D: temperature difference / %.4f, heat difference / %.4f\n",
                  dt_prev / dt, dq_prev / dq);
      EXPECT_NEAR(dt_prev / dt, 2.0, 0.15);
      EXPECT_NEAR(dq_prev / dq, 2.0, 0.15);
    }
    dt_prev = dt;
    dq_prev = dq;
  }
  // (f) second order against first order.
  const double e_imp = std::abs(r.i10.t_p[k] - l.exact(t));
  const double e_exp = std::abs(r.e10.t_p[k] - l.exact(t));
  std::printf("  D = tau/10 against the two-lump solution: implicit %.5f K, explicit %.5f K\n",
              e_imp, e_exp);
  EXPECT_LT(e_imp, 0.1 * e_exp);
}

} // namespace

int main(int argc, char** argv) {
  pulvis::fem::ParallelSession parallel(argc, argv); // MPI and PETSc for the substrate
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
