#pragma once
/// @file contact_law.hpp
/// @brief Contact laws, composed from roles at compile time: normal force, tangential spring,
/// rolling resistance.
///
/// Normal laws (xi overlap, xi_dot = d xi/dt > 0 approaching, a = sqrt(R* xi)):
/// - HertzViscoelastic (Brilliantov et al., PRE 53, 5382 (1996)):
///     F_n = (4/3) E* sqrt(R*) xi^(3/2) + 2 A E* a xi_dot
/// - HertzRestitution (Hertz with Tsuji et al., Powder Technol. 71, 239 (1992) damping):
///     F_n = (4/3) E* sqrt(R*) xi^(3/2) + eta sqrt(m* k) xi_dot,  k = 2 E* a
/// - LinearSpringDashpot (Cundall & Strack, Geotechnique 29, 47 (1979)):
///     F_n = k_n xi + eta sqrt(m* k_n) xi_dot
/// In all, F_n is clipped at zero: a contact never pulls without adhesion, and it ends when the force
/// returns to zero (this is what the restitution formulas of restitution.hpp assume).
///
/// Tangential (Cundall-Strack spring with history, Mindlin stiffness k_t = 8 G* a for Hertz):
/// the stored spring is rotated into the current tangent plane keeping its length (Luding, Granul.
/// Matter 10, 235 (2008), eq. 17), incremented by v_t dt, F_t = -k_t s - gamma_t v_t, and limited
/// to mu F_n (Coulomb); when sliding the spring is reset to s = -F_t/k_t (elastic part only, so
/// that the next trial force still opposes the slip when k_t and gamma_t change with the overlap).
/// gamma_t = A k_t (viscoelastic) or eta sqrt(m* k_t) (the others).
///
/// Rolling resistance (torque about the tangent axes, omega_r = tangential part of w_i - w_j):
/// - NoRolling
/// - ConstantTorqueRolling: M = -mu_r R* F_n omega_r/|omega_r| (model A of Ai et al., Powder
///   Technol. 206, 269 (2011)), capped so that it cannot reverse omega_r within one step.
/// - ElasticPlasticRolling (EPSD, model C of Ai et al. 2011): M <- M - k_r omega_r dt,
///   k_r = 2.25 k_n mu_r^2 R*^2, |M| <= mu_r R* F_n, plus viscous damping 2 zeta sqrt(I_r k_r)
///   (zeta = 0.3) while the spring is below its limit.

#include "dem/pair_params.hpp"

#include "base/vec3.hpp"

#include <algorithm>
#include <cmath>

namespace pulvis::dem {

/// Geometry and kinematics of one contact, seen from particle i (partner j, or a wall).
struct ContactState {
  Vec3   n;                ///< unit normal pointing from j to i
  double overlap = 0;      ///< xi > 0 [m]
  double r_star  = 0;      ///< reduced radius [m]
  double m_star  = 0;      ///< reduced mass [kg]
  double arm_i   = 0;      ///< distance from centre of i to the contact point [m]
  double arm_j   = 0;      ///< same for j (0 for a wall)
  Vec3   v_rel;            ///< velocity of i relative to j at the contact point [m/s]
  Vec3   omega_rel;        ///< w_i - w_j [rad/s]
  double inv_inertia_sum = 0; ///< 1/I_i + 1/I_j [1/(kg m^2)] (0 for j = wall)
};

/// History of one contact: the tangential spring and the rolling torque.
struct ContactHistory {
  Vec3 spring;  ///< tangential spring s [m]
  Vec3 rolling; ///< elastic-plastic rolling torque [N m]
};

/// What a contact does to i (j receives -force and torque_j).
struct ContactResult {
  Vec3   force;      ///< on i [N]
  Vec3   torque_i;   ///< on i [N m]
  Vec3   torque_j;   ///< on j [N m]
  double normal = 0; ///< |F_n| >= 0 [N]
  double radius = 0; ///< contact radius a = sqrt(R* xi) [m], for conduction
};

/// Normal force and the stiffness and damping the tangential role derives from it.
struct NormalForce {
  double force     = 0; ///< F_n >= 0 [N]
  double stiffness = 0; ///< tangent stiffness dF_el/dxi [N/m]
  double k_t       = 0; ///< tangential stiffness [N/m]
  double gamma_t   = 0; ///< tangential damping [N s/m]
  double radius    = 0; ///< contact radius a = sqrt(R* xi) [m]
};

/// h rotated into the plane normal to the unit n, keeping its length (zero stays zero). Branch
/// free: if h or its projection is zero the projection is returned unscaled.
[[nodiscard]] inline Vec3 rotate_into_plane(const Vec3& h, const Vec3& n) {
  const double len2 = norm2(h);
  const Vec3   t    = h - n * dot(h, n);
  const double now2 = norm2(t);
  const bool   keep = (len2 > 0) & (now2 > 0);
  return select(len2 > 0, t, h) * (keep ? std::sqrt(len2 / (now2 > 0 ? now2 : 1.0)) : 1.0);
}

/// max(0, x) as std::max(0.0, x) gives it (NaN gives 0), as a select.
[[nodiscard]] inline double clip_at_zero(double x) { return 0.0 < x ? x : 0.0; }

struct HertzViscoelastic {
  static constexpr NormalLaw law = NormalLaw::hertz_viscoelastic;
  [[nodiscard]] static NormalForce normal(const PairParams& p, double xi, double xi_dot,
                                          double r_star, double /*m_star*/) {
    const double a  = std::sqrt(r_star * xi);
    const double fe = 4.0 / 3.0 * p.e_star * a * xi;
    const double k  = 2 * p.e_star * a;
    const double kt = 8 * p.g_star * a;
    return {clip_at_zero(fe + p.a_visc * k * xi_dot), k, kt, p.a_visc * kt, a};
  }
  /// Elastic energy stored at overlap xi: (8/15) E* sqrt(R*) xi^(5/2).
  [[nodiscard]] static double energy(const PairParams& p, double xi, double r_star) {
    return 8.0 / 15.0 * p.e_star * std::sqrt(r_star) * xi * xi * std::sqrt(xi);
  }
};

struct HertzRestitution {
  static constexpr NormalLaw law = NormalLaw::hertz_restitution;
  [[nodiscard]] static NormalForce normal(const PairParams& p, double xi, double xi_dot,
                                          double r_star, double m_star) {
    const double a  = std::sqrt(r_star * xi);
    const double fe = 4.0 / 3.0 * p.e_star * a * xi;
    const double k  = 2 * p.e_star * a;
    const double kt = 8 * p.g_star * a;
    return {clip_at_zero(fe + p.eta * std::sqrt(m_star * k) * xi_dot), k, kt,
            p.eta * std::sqrt(m_star * kt), a};
  }
  [[nodiscard]] static double energy(const PairParams& p, double xi, double r_star) {
    return HertzViscoelastic::energy(p, xi, r_star);
  }
};

struct LinearSpringDashpot {
  static constexpr NormalLaw law = NormalLaw::linear;
  [[nodiscard]] static NormalForce normal(const PairParams& p, double xi, double xi_dot,
                                          double r_star, double m_star) {
    const double c = p.eta * std::sqrt(m_star * p.k_n);
    // The contact radius of a linear spring is taken as the geometric Hertz value sqrt(R* xi).
    return {clip_at_zero(p.k_n * xi + c * xi_dot), p.k_n, p.k_t,
            p.eta * std::sqrt(m_star * p.k_t), std::sqrt(r_star * xi)};
  }
  [[nodiscard]] static double energy(const PairParams& p, double xi, double /*r_star*/) {
    return 0.5 * p.k_n * xi * xi;
  }
};

/// Coulomb-limited tangential spring with history.
///
/// Written without branches (every quantity is computed, the cases are selects), so that the pair
/// kernel (pair_kernel.hpp) can evaluate it on several contacts at once in SIMD lanes. The selects
/// give exactly what the branches gave; the guarded denominators only matter in the lanes whose
/// result is discarded.
struct CoulombSpring {
  [[nodiscard, gnu::always_inline]] static Vec3 force(const PairParams& p, const ContactState& c, const NormalForce& nf,
                                  Vec3& spring, double dt) {
    const Vec3 v_t = c.v_rel - c.n * dot(c.v_rel, c.n);
    // Rotate the spring into the current tangent plane, keeping its length.
    spring = rotate_into_plane(spring, c.n);
    spring += v_t * dt;
    Vec3         f_t  = -nf.k_t * spring - nf.gamma_t * v_t;
    const double f2   = norm2(f_t);
    const double fmax = p.mu * nf.force;
    // Sliding (f2 > fmax^2 >= 0, so f2 > 0): scale F_t back to the Coulomb limit.
    const bool slide = f2 > fmax * fmax;
    f_t              = select(slide, f_t * (fmax / std::sqrt(f2 > 0 ? f2 : 1.0)), f_t);
    // Fix (verification, tests/verification/test_oblique.cpp): the spring keeps only the elastic
    // part of the limited force, s = -F_t/k_t (as LIGGGHTS does). Resetting it to
    // -(F_t + gamma_t v_t)/k_t made s point along the slip when gamma_t |v_t| > mu F_n (start of
    // a fast sliding contact); with k_t = 8 G* a and gamma_t growing as the overlap grows, the
    // next trial force -k_t s - gamma_t v_t then pointed along the slip, so friction pushed the
    // sphere forward (tangential impulse 6-12 % below mu J_n in gross sliding with damping).
    const Vec3 elastic = select(nf.k_t > 0, -f_t * (1.0 / (nf.k_t > 0 ? nf.k_t : 1.0)), Vec3{});
    spring             = select(slide, elastic, spring);
    return f_t;
  }
};

// The rolling laws are branch free too (see CoulombSpring). kHistory: the law keeps a rolling
// torque in ContactHistory::rolling (the others leave it zero).
struct NoRolling {
  static constexpr RollingLaw law      = RollingLaw::none;
  static constexpr bool       kHistory = false;
  [[nodiscard]] static Vec3 torque(const PairParams&, const ContactState&, const NormalForce&,
                                   Vec3& /*history*/, double /*dt*/) {
    return {};
  }
};

struct ConstantTorqueRolling {
  static constexpr RollingLaw law      = RollingLaw::constant_torque;
  static constexpr bool       kHistory = false;
  [[nodiscard]] static Vec3 torque(const PairParams& p, const ContactState& c,
                                   const NormalForce& nf, Vec3& /*history*/, double dt) {
    const Vec3   w_r = c.omega_rel - c.n * dot(c.omega_rel, c.n);
    const double w   = norm(w_r);
    double       m   = p.mu_roll * c.r_star * nf.force;
    // Never more than what stops the relative rolling in this step (no chatter).
    const bool   free_j = c.inv_inertia_sum > 0;
    const double stop   = w / (dt * (free_j ? c.inv_inertia_sum : 1.0));
    m                   = free_j && stop < m ? stop : m;
    return select(w == 0, Vec3{}, w_r * (-m / (w != 0 ? w : 1.0)));
  }
};

struct ElasticPlasticRolling {
  static constexpr RollingLaw law      = RollingLaw::elastic_plastic;
  static constexpr bool       kHistory = true;
  /// Critical damping ratio of the rolling spring while it is elastic (Ai et al. 2011 use 0.3);
  /// without it the elastic rolling mode of a resting sphere never decays.
  static constexpr double kDampingRatio = 0.3;
  [[nodiscard]] static Vec3 torque(const PairParams& p, const ContactState& c,
                                   const NormalForce& nf, Vec3& m_r, double dt) {
    const Vec3 w_r = c.omega_rel - c.n * dot(c.omega_rel, c.n);
    m_r            = rotate_into_plane(m_r, c.n);
    const double k_r = 2.25 * nf.stiffness * p.mu_roll * p.mu_roll * c.r_star * c.r_star;
    m_r -= w_r * (k_r * dt);
    const double mmax = p.mu_roll * c.r_star * nf.force;
    const double m2   = norm2(m_r);
    // Fully mobilised: the spring is held at its limit, and no viscous part (model C of Ai et al.).
    const bool full = m2 > mmax * mmax;
    m_r             = select(full, m_r * (mmax / std::sqrt(m2 > 0 ? m2 : 1.0)), m_r);
    // Viscous part C_r = 2 zeta sqrt(I_r k_r), with I_r = 1/(1/I_i + 1/I_j), capped so that it
    // cannot reverse omega_r within one step; none against a wall that cannot turn.
    const bool   free_j = !(c.inv_inertia_sum <= 0);
    const double iis    = free_j ? c.inv_inertia_sum : 1.0;
    double       c_r    = 2 * kDampingRatio * std::sqrt(k_r / iis);
    const double stop   = 1.0 / (dt * iis);
    c_r                 = stop < c_r ? stop : c_r;
    return select(full | !free_j, m_r, m_r - w_r * c_r);
  }
};

/// A complete contact law.
template <class Normal, class Rolling, class Tangential = CoulombSpring> struct ContactLaw {
  using normal_type  = Normal;
  using rolling_type = Rolling;

  /// Force and torques of one contact; updates its history.
  [[nodiscard, gnu::always_inline]] static ContactResult evaluate(const PairParams& p, const ContactState& c,
                                              ContactHistory& h, double dt) {
    const double      xi_dot = -dot(c.v_rel, c.n);
    const NormalForce nf     = Normal::normal(p, c.overlap, xi_dot, c.r_star, c.m_star);
    const Vec3        f_t    = Tangential::force(p, c, nf, h.spring, dt);
    const Vec3        m_roll = Rolling::torque(p, c, nf, h.rolling, dt);
    const Vec3        nxf    = cross(c.n, f_t);
    ContactResult     r;
    r.force    = c.n * nf.force + f_t;
    r.torque_i = -c.arm_i * nxf + m_roll;
    r.torque_j = -c.arm_j * nxf - m_roll;
    r.normal   = nf.force;
    r.radius   = nf.radius;
    return r;
  }
};

} // namespace pulvis::dem
