// The mechanical energy ledger of a contact, for every normal law: Solver::energies()'s stored
// energy U (pe_elastic in series.csv) against the dashpots' and the hysteresis' dissipation.
//
// Ledger. For two spheres meeting head on (or one sphere and a plane), xi the overlap (negative:
// a gap) and f the normal force on them (> 0 repulsive) as the solver applied it,
//   KE + U + D_nc + D_hyst = const,
// with U = energies().elastic (the branch's stored energy: jkr.hpp, dmt.hpp, hertz.hpp,
// hamaker.hpp), D_nc = int (f - f_el) dxi the work of everything but the branch's elastic force
// f_el (the dashpots, and the clip of a Hertz contact at zero force), and D_hyst the jumps of U
// where the branch changes, J = U_before(xi) - U_after(xi): for JKR J_touch = -U(xi = 0) at the
// snap-in and J_break = U(xi_c) at the break, whose sum is the loop area W of
// tests/verification/test_cohesion.cpp (0.257413 F_c a0^2/R*); for DMT, Hertz and van der Waals
// the force is a function of xi alone and J = 0. The theory's J is computed here by quadrature of
// F dxi along the parametric JKR curve (xi(a), F(a)), not from jkr.hpp's closed form; D_nc uses
// the law's elastic force (checked against the analytic curves in test_cohesion.cpp), not U.
//
// Tolerance, from the integrator. Velocity Verlet's kick-drift-kick gives exactly, per step,
//   KE_(n+1) - KE_n = -(1/2)(f_n + f_(n+1)) (xi_(n+1) - xi_n) + (f_(n+1)^2 - f_n^2) dt^2/(8 m*)
// (m* the reduced mass: the two kicks of each sphere), so with D_nc summed by the same
// trapezoidal rule the ledger differs from a constant by
//   (a) the bounded term (f_n^2 + f_0^2) dt^2/(8 m*), which telescopes (the shadow energy), and
//   (b) the trapezoidal rule's error on f_el against U = int f_el dxi: -(dxi^3/12) f_el'' per
//       step, O(dt^2) over a contact; estimated as |dxi| |d2f|/12 from the second difference d2f
//       of f_el along the steps (d2f = f_el'' dxi^2 for even steps), doubled for the uneven
//       steps in xi, and summed in absolute value;
//   (c) at a step in which the branch changes (a force jump dF, at xi_e within the step):
//       |drop - J| = |dF| |dxi| |1/2 - alpha|, alpha = (xi_e - xi_n)/dxi, i.e. at most
//       (1/2)|dF||dxi| = O(v dt), first order (a force that jumps is not smooth: Verlet's shadow
//       energy does not exist across it), plus the change of the old branch's force within the
//       step, (1/2)|dxi||f_old(xi_(n+1)) - f_old(xi_n)| (JKR's force has a vertical tangent at
//       the break). A van der Waals cut-off is such a jump without a change of branch.
// The ledger is checked at every step against the sum of (a) + (b) + (c) so far; the hysteresis
// per touch-and-break cycle, measured as the ledger's drops over the event steps, against W
// within the events' (c). The steps are 1/200 of the neck period (jkr_neck_time) or the Hertz
// contact time, as in test_cohesion.cpp (the Hertz reference also 1/100, for the order); each case
// runs in well under a second.
#include "verification_common.hpp"

#include "dem/contact/pair_params.hpp"
#include "dem/contact/time_step.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

using namespace pulvis;
using namespace pulvis::dem;
using namespace pulvis::dem::verification;

namespace {

constexpr double kR     = 10e-6; // sphere radius [m]
constexpr double kRho   = 2500;
constexpr double kE     = 1e9; // soft enough that adhesion is strong (a0 ~ R/25)
constexpr double kNu    = 0.25;
constexpr double kGamma = 0.05; // surface energy [J/m^2], w = 2 gamma

/// A frictionless material (no tangential force: head-on contacts store no tangential energy,
/// which energies() does not count), elastic unless `a_visc` > 0 [s] (viscoelastic A).
Material material(double a_visc, double gamma = 0, double hamaker = 0) {
  Material m           = make_material(kE, kRho, kNu, 0);
  m.damping.constant_a = a_visc;
  if (gamma > 0)
    m.properties["surface_energy"] = gamma;
  if (hamaker > 0) {
    m.properties["hamaker_constant"] = hamaker;
    m.properties["vdw_min_gap"]      = 0.4e-9;
    m.properties["vdw_cutoff"]       = 100e-9;
  }
  return m;
}

template <class N, class V = NoVanDerWaals>
using Law = ContactLaw<N, ViscoelasticDamping, CoulombSpring, NoRolling, NoTwisting, V>;

/// The JKR curve in its parametric form (test_cohesion.cpp's reference), and the stored energy
/// of its two ends by quadrature of F dxi from a = 0 (the pair apart).
struct JkrCurve {
  double e_star, r_star, w, a0, f_c, xi_c;
  JkrCurve(const PairParams& p, double rs)
      : e_star(p.e_star), r_star(rs), w(p.w_adhesion),
        a0(std::cbrt(9 * kPi * w * r_star * r_star / (2 * e_star))), f_c(1.5 * kPi * w * r_star),
        xi_c(-0.75 * std::cbrt(kPi * kPi * w * w * r_star / (e_star * e_star))) {}
  [[nodiscard]] double xi(double a) const {
    return a * a / r_star - std::sqrt(2 * kPi * w * a / e_star);
  }
  [[nodiscard]] double force(double a) const {
    return 4 * e_star * a * a * a / (3 * r_star) - std::sqrt(8 * kPi * w * e_star * a * a * a);
  }
  /// int_0^a F dxi along the curve (trapezoidal in a; the integrand F dxi/da ~ a near 0).
  [[nodiscard]] double work_to(double a_end) const {
    const int n = 200000;
    double    u = 0;
    for (int k = 0; k < n; ++k) {
      const double a1 = a_end * k / n, a2 = a_end * (k + 1) / n;
      u += 0.5 * (force(a1) + force(a2)) * (xi(a2) - xi(a1));
    }
    return u;
  }
  [[nodiscard]] double u_touch() const { return work_to(std::cbrt(4.0 / 9.0) * a0); }
  [[nodiscard]] double u_break() const { return work_to(a0 / std::cbrt(36.0)); }
  [[nodiscard]] double loop() const { return u_break() - u_touch(); }
};

/// One step's record: overlap, kinetic and stored energy, the applied normal force, and whether
/// the law holds the pair in contact.
struct Sample {
  double xi = 0, ke = 0, u = 0, f = 0;
  bool   formed = false;
};

struct Case {
  std::function<double(const Sample&, bool formed)> elastic; ///< f_el on a branch at xi
  std::function<double(bool before, bool after)>    jump;    ///< J of the theory
  double                                            m_star = 0, dt = 0;
  double cutoff = -1, cutoff_jump = 0; ///< a force jump at gap `cutoff` without a branch change
};

/// The ledger over a run (see the file comment).
struct Audit {
  double max_excess   = 0; ///< largest |ledger - ledger_0| - tolerance (<= 0: closed)
  double max_error    = 0; ///< largest |ledger - ledger_0|
  double final_tol    = 0;
  double measured_hys = 0, theory_hys = 0, events_tol = 0; ///< over the branch changes
  double dashpots = 0;                                     ///< D_nc at the end
  int    touches = 0, breaks = 0;
  double e0 = 0; ///< KE + U at the start
};

Audit audit(const std::vector<Sample>& s, const Case& c) {
  Audit a;
  a.e0 = s[0].ke + s[0].u;
  std::vector<double> fel(s.size());
  for (std::size_t n = 0; n < s.size(); ++n)
    fel[n] = c.elastic(s[n], s[n].formed);
  double       d_nc = 0, d_hys = 0, tol_steps = 0, e_prev = a.e0;
  const double shadow = c.dt * c.dt / (8 * c.m_star);
  for (std::size_t n = 1; n < s.size(); ++n) {
    const double dxi = s[n].xi - s[n - 1].xi;
    // D_nc: the work of f - f_el, each on the branch it was applied on.
    d_nc += 0.5 * ((s[n - 1].f - fel[n - 1]) + (s[n].f - fel[n])) * dxi;
    const double e_mech = s[n].ke + s[n].u + d_nc;
    if (s[n].formed != s[n - 1].formed) { // (c): the branch changed within this step
      const double j  = c.jump(s[n - 1].formed, s[n].formed);
      const double df = std::abs(c.elastic(s[n], s[n].formed) - c.elastic(s[n], s[n - 1].formed));
      const double tol =
          0.5 * df * std::abs(dxi) +
          0.5 * std::abs(dxi) * std::abs(c.elastic(s[n], s[n - 1].formed) - fel[n - 1]);
      a.measured_hys += e_prev - e_mech;
      a.theory_hys += j;
      a.events_tol += tol;
      d_hys += j;
      tol_steps += tol;
      (s[n].formed ? a.touches : a.breaks) += 1;
    } else if (c.cutoff > 0 && !s[n].formed && (-s[n].xi < c.cutoff) != (-s[n - 1].xi < c.cutoff)) {
      tol_steps +=
          0.5 * c.cutoff_jump * std::abs(dxi) + 0.5 * std::abs(dxi) * std::abs(fel[n] - fel[n - 1]);
    } else {
      // (b), the trapezoidal rule's error estimate from the second difference about this step
      // (centred at its end, or at its start on the last step), twice; not across a branch
      // change (the jump is (c)'s).
      const std::size_t m = n + 1 < s.size() ? n : n - 1;
      if (m >= 1 && s[m + 1].formed == s[m].formed && s[m - 1].formed == s[m].formed)
        tol_steps += 2 * std::abs(dxi) * std::abs(fel[m + 1] - 2 * fel[m] + fel[m - 1]) / 12;
    }
    const double err = std::abs(e_mech + d_hys - a.e0);
    const double tol = tol_steps + (s[n].f * s[n].f + s[0].f * s[0].f) * shadow; // + (a)
    a.max_error      = std::max(a.max_error, err);
    a.max_excess     = std::max(a.max_excess, err - tol);
    a.final_tol      = tol;
    e_prev           = e_mech;
  }
  a.dashpots = d_nc;
  return a;
}

/// Two equal spheres meeting head on at relative speed v from a surface gap `gap`, `steps` steps
/// of dt, sampled after each (or with `wall`, one sphere onto the plane z = 0 at speed v).
template <class L>
std::vector<Sample> run(const Material& m, double v, double gap, double dt, long steps, bool wall) {
  SolverSettings s;
  s.domain.lower = {-1e-3, -1e-3, -1e-3};
  s.domain.upper = {1e-3, 1e-3, 1e-3};
  s.gravity      = {};
  s.contact      = models_of<L>();
  s.materials    = {m};
  s.skin         = 0.1 * kR;
  s.dt           = dt;
  ParticleStore     ps;
  std::vector<Wall> walls;
  if (wall) {
    ps.add({0, 0, kR + gap}, {0, 0, -v}, kR, kRho, 0, 0);
    walls.push_back(floor_wall());
  } else {
    ps.add({-kR - 0.5 * gap, 0, 0}, {0.5 * v, 0, 0}, kR, kRho, 0, 0);
    ps.add({kR + 0.5 * gap, 0, 0}, {-0.5 * v, 0, 0}, kR, kRho, 0, 1);
  }
  Solver              solver(s, std::move(ps), std::move(walls));
  std::vector<Sample> out;
  auto                record = [&] {
    const auto& p = solver.particles();
    const auto  e = solver.energies();
    Sample      q;
    q.ke = e.kinetic();
    q.u  = e.elastic;
    if (wall) {
      q.xi = kR - p.x[0].z;
      q.f  = p.force[0].z;
    } else {
      const Vec3   d    = p.x[0] - p.x[1];
      const double dist = norm(d);
      q.xi              = 2 * kR - dist;
      q.f               = dot(p.force[0], d / dist);
    }
    q.formed = solver.totals().contacts > 0;
    out.push_back(q);
  };
  record();
  for (long k = 0; k < steps; ++k) {
    solver.step();
    record();
  }
  return out;
}

/// The elastic force of law L's branches at a sample (R* and pair of material m).
template <class L> Case make_case(const Material& m, double r_star, double m_star, double dt) {
  const PairParams pp = mix(m, m, models_of<L>());
  Case             c;
  c.m_star  = m_star;
  c.dt      = dt;
  c.elastic = [pp, r_star](const Sample& q, bool formed) {
    using V = typename L::van_der_waals_type;
    if (formed) // a Hertz branch evaluated past its end (the event step): its value at 0
      return L::normal_type::elastic(pp, L::adhesive ? q.xi : std::max(q.xi, 0.0), r_star).force;
    if constexpr (V::active)
      return V::force(pp, -q.xi, r_star);
    return 0.0;
  };
  c.jump = [](bool, bool) { return 0.0; };
  return c;
}

void report(const char* name, const Audit& a) {
  std::printf("%s: touches %d, breaks %d; ledger error max %.3e J = %.3e of KE+U(0) (tolerance "
              "at the end %.3e J); hysteresis %.6e J measured, %.6e J theory (events' "
              "tolerance %.2e J); dashpots %.4e J\n",
              name, a.touches, a.breaks, a.max_error, a.max_error / std::abs(a.e0), a.final_tol,
              a.measured_hys, a.theory_hys, a.events_tol, a.dashpots);
}

struct JkrRun {
  Audit  audit;
  double v_s = 0, loop = 0;
};

/// A JKR pair (or a sphere and a JKR plane) at v_over_vs times the elastic sticking velocity
/// (of JKR alone); with `hamaker` > 0, van der Waals across the gap too.
template <class V = NoVanDerWaals>
JkrRun jkr(double v_over_vs, double a_visc, bool wall, double hamaker = 0) {
  using L               = Law<Jkr, V>;
  const Material   m    = material(a_visc, kGamma, hamaker);
  const PairParams pp   = mix(m, m, models_of<L>());
  const double     mass = sphere_mass(kR, kRho);
  const double     rs   = wall ? kR : 0.5 * kR;
  const double     ms   = wall ? mass : 0.5 * mass;
  const JkrCurve   curve(pp, rs);
  JkrRun           out;
  out.loop             = curve.loop();
  out.v_s              = std::sqrt(2 * out.loop / ms);
  const double v       = v_over_vs * out.v_s;
  const double t_neck  = jkr_neck_time(ms, rs, pp.e_star, pp.w_adhesion);
  const double dt      = std::min(t_neck, hertz_contact_time(ms, rs, pp.e_star, v)) / 200;
  const double gap     = 2e-3 * kR;
  const long   steps   = long((gap / v + 40 * t_neck) / dt);
  const auto   samples = run<L>(m, v, gap, dt, steps, wall);
  Case         c       = make_case<L>(m, rs, ms, dt);
  // With van der Waals a formed contact keeps the gap's U(0) (Solver::energies), the pair apart
  // has U(s) = -int_s^s_max |F| ds: the closed-form integral of hamaker.hpp's force.
  double u0 = 0, u_c = 0;
  if constexpr (V::active) {
    auto u_gap = [&](double gap_s) {
      const double s_min = pp.vdw_min_gap, s_max = pp.vdw_cutoff, k = pp.hamaker * rs / 6;
      if (gap_s >= s_max)
        return 0.0;
      return gap_s >= s_min ? -k * (1 / gap_s - 1 / s_max)
                            : -k * (1 / s_min - 1 / s_max + (s_min - gap_s) / (s_min * s_min));
    };
    u0  = u_gap(0);
    u_c = u_gap(-curve.xi_c);
  }
  const double j_touch = -curve.u_touch(), j_break = curve.u_break() + u0 - u_c;
  c.jump = [=](bool before, bool after) {
    return !before && after ? j_touch : (before && !after ? j_break : 0.0);
  };
  out.audit = audit(samples, c);
  return out;
}

} // namespace

TEST(EnergyAudit, JkrCurveEnergiesAreTheKnownFractionsOfTheLoop) {
  // The quadrature reference against the closed forms of jkr.hpp's comment (independent: the
  // constants were derived from U(a), this integrates F dxi): u(touch) = -4 18^(1/3)/45,
  // u(break) = 6^(2/3)/135 in units of F_c a0^2/R*; quadrature error ~1e-9 of them.
  const Material   m  = material(0, kGamma);
  const PairParams pp = mix(m, m, models_of<Law<Jkr>>());
  const JkrCurve   curve(pp, 0.5 * kR);
  const double     unit = curve.f_c * curve.a0 * curve.a0 / curve.r_star;
  EXPECT_NEAR(curve.u_touch() / unit, -4 * std::cbrt(18.0) / 45, 1e-7);
  EXPECT_NEAR(curve.u_break() / unit, std::cbrt(36.0) / 135, 1e-7);
  // Jkr::energy is the same function of the state: at touch and at the break.
  EXPECT_NEAR(Jkr::energy(pp, 0.0, curve.r_star), curve.u_touch(), 1e-7 * unit);
  EXPECT_NEAR(Jkr::energy(pp, curve.xi_c * (1 - 1e-12), curve.r_star), curve.u_break(),
              1e-6 * unit);
}

namespace {
/// An elastic JKR pair at `ratio` times the sticking velocity: one snap-in, one break, the
/// ledger closed, and the hysteresis the loop W (the spheres leave with KE_0 - W).
JkrRun expect_rebound(double ratio, const char* label) {
  const JkrRun r = jkr(ratio, 0, false);
  report(label, r.audit);
  EXPECT_EQ(r.audit.touches, 1);
  EXPECT_EQ(r.audit.breaks, 1);
  EXPECT_LE(r.audit.max_excess, 0.0) << "ledger error " << r.audit.max_error;
  EXPECT_NEAR(r.audit.measured_hys, r.loop, r.audit.events_tol);
  return r;
}
} // namespace

TEST(EnergyAudit, JkrRebounds) {
  const JkrRun r = expect_rebound(2.0, "JKR elastic, v = 2 v_s");
  EXPECT_LT(r.audit.events_tol, 0.05 * r.loop); // the check means something
  EXPECT_LT(r.audit.final_tol, 0.05 * r.loop);
}

TEST(EnergyAudit, JkrReboundsJustAboveTheStickingVelocity) {
  (void)expect_rebound(1.1, "JKR elastic, v = 1.1 v_s");
}

TEST(EnergyAudit, JkrSticksBelowTheStickingVelocity) {
  // At 0.9 v_s the pair snaps in and never breaks (no damping: it oscillates on the curve, its
  // negative-overlap part included, which the old audit dropped): the loss is the snap-in alone.
  const JkrRun r = jkr(0.9, 0, false);
  report("JKR elastic, v = 0.9 v_s", r.audit);
  EXPECT_EQ(r.audit.touches, 1);
  EXPECT_EQ(r.audit.breaks, 0);
  EXPECT_LE(r.audit.max_excess, 0.0) << "ledger error " << r.audit.max_error;
  const Material m = material(0, kGamma);
  const JkrCurve curve(mix(m, m, models_of<Law<Jkr>>()), 0.5 * kR);
  EXPECT_NEAR(r.audit.measured_hys, -curve.u_touch(), r.audit.events_tol);
}

TEST(EnergyAudit, JkrWithDampingAndOnAWall) {
  // Viscoelastic damping on the JKR curve (A = 2e-8 s): the dashpots take their share too, the
  // ledger closes with both; and a sphere onto a JKR plane (R* = R, m* = m; the wall's history).
  for (double v : {0.9, 1.5, 3.0}) {
    const JkrRun r = jkr(v, 2e-8, false);
    report(("JKR damped, v/v_s = " + std::to_string(v)).c_str(), r.audit);
    EXPECT_GE(r.audit.touches, 1);
    EXPECT_GT(r.audit.dashpots, 0);
    EXPECT_LE(r.audit.max_excess, 0.0) << v;
    EXPECT_NEAR(r.audit.measured_hys, r.audit.theory_hys, r.audit.events_tol) << v;
  }
  for (double v : {0.8, 2.0}) {
    const JkrRun r = jkr(v, 0, true);
    report(("JKR wall, v/v_s = " + std::to_string(v)).c_str(), r.audit);
    EXPECT_EQ(r.audit.touches, 1);
    EXPECT_EQ(r.audit.breaks, v > 1 ? 1 : 0);
    EXPECT_LE(r.audit.max_excess, 0.0) << v;
    EXPECT_NEAR(r.audit.measured_hys, v > 1 ? r.loop : r.audit.theory_hys, r.audit.events_tol);
  }
}

TEST(EnergyAudit, JkrWithVanDerWaals) {
  // JKR in contact, Hamaker's attraction across the gap (Parteli et al. 2014's pair): the pair
  // apart holds U_vdW(s), a formed contact U_JKR(xi) + U_vdW(0), so the snap-in loses -U_JKR(0)
  // and the break U_JKR(xi_c) + U_vdW(0) - U_vdW(-xi_c). A = 5e-19 J.
  for (double v : {0.9, 2.0}) {
    const JkrRun r = jkr<HamakerVanDerWaals>(v, 0, false, 5e-19);
    report(("JKR + van der Waals, v/v_s(JKR) = " + std::to_string(v)).c_str(), r.audit);
    EXPECT_EQ(r.audit.touches, 1);
    EXPECT_LE(r.audit.max_excess, 0.0) << v;
    EXPECT_NEAR(r.audit.measured_hys, r.audit.theory_hys, r.audit.events_tol) << v;
  }
}

namespace {

/// A pair of law L (material m) at relative speed v from a gap, audited; dt = t_c/200 (the Hertz
/// contact time at v), for the time to cross the gap twice and `run_time_factor` contacts.
template <class L>
Audit pair_audit(const Material& m, double v, double gap, double run_time_factor,
                 double cutoff = -1, double cutoff_jump = 0) {
  const PairParams pp = mix(m, m, models_of<L>());
  const double     ms = 0.5 * sphere_mass(kR, kRho), rs = 0.5 * kR;
  const double     t_c = hertz_contact_time(ms, rs, pp.e_star, v);
  const double     dt  = t_c / 200;
  const long       n   = long((2 * gap / v + run_time_factor * t_c) / dt);
  const auto       smp = run<L>(m, v, gap, dt, n, false);
  Case             c   = make_case<L>(m, rs, ms, dt);
  c.cutoff             = cutoff;
  c.cutoff_jump        = cutoff_jump;
  return audit(smp, c);
}

} // namespace

TEST(EnergyAudit, HertzViscoelasticReference) {
  // The reference law: the ledger closes with the dashpots (and the clip at zero force) alone,
  // and with dt halved its error falls as dt^2 (velocity Verlet, second order, no force jump:
  // the Hertz force is continuous at touch). Order band [1.7, 2.3] as test_energy.cpp's.
  const Material m = material(1e-7);
  Audit          a[2];
  for (int l = 0; l < 2; ++l) {
    const PairParams pp = mix(m, m, choose<Hertz, ViscoelasticDamping>());
    const double     ms = 0.5 * sphere_mass(kR, kRho), rs = 0.5 * kR, v = 0.5;
    const double     t_c = hertz_contact_time(ms, rs, pp.e_star, v), dt = t_c / (100 << l);
    const auto       smp = run<Law<Hertz>>(m, v, 1e-3 * kR, dt, long(3 * t_c / dt), false);
    a[l]                 = audit(smp, make_case<Law<Hertz>>(m, rs, ms, dt));
    report(l == 0 ? "Hertz viscoelastic, dt = t_c/100" : "Hertz viscoelastic, dt = t_c/200", a[l]);
    EXPECT_EQ(a[l].touches, 1);
    EXPECT_EQ(a[l].breaks, 1);
    EXPECT_LE(a[l].max_excess, 0.0);
    EXPECT_GT(a[l].dashpots, 0.1 * a[l].e0); // restitution well below 1: the ledger is tested
  }
  const double order = std::log2(a[0].max_error / a[1].max_error);
  std::printf("Hertz viscoelastic: order of the ledger error %.3f\n", order);
  EXPECT_GT(order, 1.7);
  EXPECT_LT(order, 2.3);
}

TEST(EnergyAudit, DmtHasNoHysteresis) {
  // DMT's force is a function of xi alone: its jump of 2 pi w R* at touch stores and dissipates
  // nothing (J = 0 at touch and at separation, within (c)).
  for (double a_visc : {0.0, 2e-8}) {
    const Material m = material(a_visc, kGamma);
    const Audit    a = pair_audit<Law<Dmt>>(m, 0.2, 2e-3 * kR, 4);
    report(a_visc > 0 ? "DMT damped, v = 0.2 m/s" : "DMT elastic, v = 0.2 m/s", a);
    EXPECT_GE(a.touches, 1);
    EXPECT_LE(a.max_excess, 0.0) << a_visc;
    EXPECT_NEAR(a.measured_hys, 0.0, a.events_tol) << a_visc;
    EXPECT_EQ(a.theory_hys, 0.0);
  }
}

TEST(EnergyAudit, HamakerVanDerWaalsAcrossTheGapAndTheCutoff) {
  // Hertz with Hamaker's attraction from beyond the cut-off (s_max = 100 nm) in: U(s) of the gap
  // (hamaker.hpp), continuous at s_max and at touch (the contact keeps U(0)); the force jumps at
  // both, by A R*/(6 s_max^2) and A R*/(6 s_min^2), costing (c) each crossing. Elastic, the pair
  // leaves as fast as it came; damped, the dashpots take their share. A = 5e-19 J makes U(0)
  // (-2e-15 J) of the order of the kinetic energy at 0.03 m/s.
  for (double a_visc : {0.0, 1e-7}) {
    const Material   m  = material(a_visc, 0, 5e-19);
    const PairParams pp = mix(m, m, models_of<Law<Hertz, HamakerVanDerWaals>>());
    const double     rs = 0.5 * kR;
    const Audit      a  = pair_audit<Law<Hertz, HamakerVanDerWaals>>(
        m, 0.03, 150e-9, 4, pp.vdw_cutoff, pp.hamaker * rs / (6 * pp.vdw_cutoff * pp.vdw_cutoff));
    report(a_visc > 0 ? "Hertz + van der Waals damped" : "Hertz + van der Waals elastic", a);
    EXPECT_GE(a.touches, 1);
    EXPECT_LE(a.max_excess, 0.0) << a_visc;
    EXPECT_NEAR(a.measured_hys, 0.0, a.events_tol) << a_visc;
    EXPECT_LT(HamakerVanDerWaals::energy(pp, 0, rs), -0.3 * a.e0); // van der Waals matters
  }
}
