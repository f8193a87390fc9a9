#pragma once
/// @file contact_law.hpp
/// @brief A contact law: one model per role, composed at compile time.
///
/// evaluate() runs the roles in order on one contact (the pair kernel and the walls call the same
/// function): the normal model's elastic force F_el, stiffness k, tangential stiffness k_t and
/// contact radius a; the damping model's coefficients c(k) and c(k_t), each at most what the step
/// integrates (damping_limit.hpp), and, beyond an onset depth, the stiff core (overlap_core.hpp)
/// give
///   F_n = max(0, F_el + c(k) xi_dot + F_core),  gamma_t = c(k_t)
/// (clipped at zero: a contact never pulls without adhesion, and it ends when the force returns to
/// zero, as the restitution formulas of restitution.hpp assume; an adhesive law is not clipped
/// and limits friction by |F_n + 2 F_c|); then the tangential force, the rolling torque and the
/// twisting torque; a law that acts beyond contact (adhesion, van der Waals) decides first whether
/// the pair is in contact (evaluate_reaching). Every model is branch free, so that the
/// whole law vectorises across contacts (pair_kernel.hpp).

#include "dem/contact/contact_state.hpp"
#include "dem/contact/damping_limit.hpp"
#include "dem/contact/model_list.hpp"
#include "dem/contact/overlap_core.hpp"

#include <algorithm>
#include <cmath>

namespace pulvis::dem {

/// True for a normal model that pulls (jkr.hpp, dmt.hpp).
template <class Normal> inline constexpr bool is_adhesive = requires {
  Normal::adhesive;
};

template <class Normal, class Damping, class Tangential, class Rolling, class Twisting,
          class VanDerWaals>
struct ContactLaw {
  using normal_type        = Normal;
  using damping_type       = Damping;
  using tangential_type    = Tangential;
  using rolling_type       = Rolling;
  using twisting_type      = Twisting;
  using van_der_waals_type = VanDerWaals;
  /// The models in the order of ContactRoles.
  using models = TypeList<Normal, Damping, Tangential, Rolling, Twisting, VanDerWaals>;

  static constexpr bool adhesive = is_adhesive<Normal>;
  /// The law acts beyond contact: an adhesive contact holds to a negative overlap, van der Waals
  /// pulls across a gap. Such a law is evaluated on every pair within its reach (and reads and
  /// sets ContactState::bonded / ContactResult::contact); the others only on touching pairs.
  static constexpr bool reaches = adhesive || VanDerWaals::active;

  /// How far beyond contact [m] the law can act on a pair of reduced radius r_star.
  template <class P> [[nodiscard]] static double reach(const P& p, double r_star) {
    double r = 0;
    if constexpr (adhesive)
      r = -Normal::break_overlap(p, r_star);
    if constexpr (VanDerWaals::active)
      r = std::max(r, VanDerWaals::reach(p));
    return r;
  }

  /// The normal model solves for its contact radius (jkr.hpp: the quartic's closed-form root, a
  /// long chain of dependent roots and divisions). The pair kernel then computes the radius of a
  /// whole block of contacts in a first, short loop, where the processor overlaps the chains of
  /// many contacts, and passes it to evaluate_given (pair_kernel.cpp).
  static constexpr bool radius_first = requires { Normal::radius_first; };

  /// A pair within reach is in contact: it touches, or (adhesive) it was in contact and has not
  /// yet reached its break.
  template <class P>
  [[nodiscard, gnu::always_inline]] static bool in_contact(const P& p, const ContactState& c) {
    bool contact = c.overlap >= 0;
    if constexpr (adhesive)
      contact = contact | (c.bonded & Normal::holds(p, c.overlap, c.r_star));
    return contact;
  }

  /// The contact radius evaluate_given expects (only for radius_first): that of the overlap the
  /// roles run on (0 for a pair within reach but not in contact).
  template <class P>
  [[nodiscard, gnu::always_inline]] static double radius(const P& p, const ContactState& c) {
    static_assert(radius_first);
    const double xi = reaches ? (in_contact(p, c) ? c.overlap : 0.0) : c.overlap;
    return Normal::contact_radius(p, xi, c.r_star);
  }

  /// A contact held at rest (powder frozen under a build's top layers, Solver::freeze_below):
  /// whether it is in contact and its radius, for conduction; no force, no history. The radius
  /// is the one evaluate would give at this overlap (for Hertz and the linear spring the
  /// geometric sqrt(r* xi), for JKR the root of its quartic at the contact's E* and w).
  template <class P>
  [[nodiscard, gnu::always_inline]] static ContactResult at_rest(const P&            p,
                                                                 const ContactState& c) {
    ContactResult r;
    r.contact = in_contact(p, c);
    if (r.contact) {
      if constexpr (radius_first)
        r.radius = radius(p, c);
      else
        r.radius = Normal::elastic(p, c.overlap, c.r_star).radius;
    }
    return r;
  }

  /// The dashpots at elastic state e (reduced mass m_star, step dt), the damping limit included.
  template <class P>
  [[nodiscard, gnu::always_inline]] static Dashpots dashpots(const P& p, const ElasticForce& e,
                                                             double m_star, double dt) {
    Dashpots d{Damping::coefficient(p, e.stiffness, m_star),
               Damping::coefficient(p, e.k_t, m_star)};
    if constexpr (requires { p.damping_limit; }) { // what the step integrates (damping_limit.hpp)
      d.normal     = limited_damping(d.normal, p.damping_limit.normal, m_star, dt);
      d.tangential = limited_damping(d.tangential, p.damping_limit.tangential, m_star, dt);
    }
    return d;
  }
  /// The same at overlap xi of a contact of effective radius r_star (for `pulvis check`).
  template <class P>
  [[nodiscard]] static Dashpots dashpots_at(const P& p, double xi, double r_star, double m_star,
                                            double dt) {
    ElasticForce e;
    if constexpr (radius_first)
      e = Normal::elastic_at(p, xi, r_star, Normal::contact_radius(p, xi, r_star));
    else
      e = Normal::elastic(p, xi, r_star);
    return dashpots(p, e, m_star, dt);
  }

  /// Force and torques of one contact; updates its history.
  template <class P>
  [[nodiscard, gnu::always_inline]] static ContactResult evaluate(const P& p, const ContactState& c,
                                                                  ContactHistory& h, double dt) {
    if constexpr (radius_first)
      return evaluate_given(p, c, h, dt, radius(p, c));
    else
      return evaluate_given(p, c, h, dt, 0.0);
  }

  /// evaluate with the contact radius a = radius(p, c) computed before (ignored, and not needed,
  /// unless radius_first).
  template <class P>
  [[nodiscard, gnu::always_inline]] static ContactResult
  evaluate_given(const P& p, const ContactState& c, ContactHistory& h, double dt, double a) {
    if constexpr (reaches)
      return evaluate_reaching(p, c, h, dt, a);
    else
      return evaluate_contact(p, c, h, dt, c.overlap, a);
  }

private:
  /// The roles on a contact at overlap xi (the normal force clipped at zero without adhesion).
  template <class P>
  [[nodiscard, gnu::always_inline]] static ContactResult
  evaluate_contact(const P& p, const ContactState& c, ContactHistory& h, double dt, double xi,
                   [[maybe_unused]] double a) {
    const double xi_dot = -dot(c.v_rel, c.n);
    ElasticForce e;
    if constexpr (radius_first)
      e = Normal::elastic_at(p, xi, c.r_star, a);
    else
      e = Normal::elastic(p, xi, c.r_star);
    const auto [c_n, g_t] = dashpots(p, e, c.m_star, dt);
    double f_n            = e.force + c_n * xi_dot;
    if constexpr (requires { p.core; }) // beyond its onset depth (overlap_core.hpp)
      f_n += overlap_core_force(p.core, xi, xi_dot, c.depth_scale, c.m_star, dt);
    NormalForce nf;
    if constexpr (adhesive) {
      nf.force = f_n;
      nf.load  = std::abs(f_n + 2 * e.adhesion);
    } else {
      nf.force = clip_at_zero(f_n);
      nf.load  = nf.force;
    }
    nf.stiffness         = e.stiffness;
    nf.k_t               = e.k_t;
    nf.gamma_t           = g_t;
    nf.radius            = e.radius;
    const Vec3    f_t    = Tangential::force(p, c, nf, h.spring, dt);
    const Vec3    m_roll = Rolling::torque(p, c, nf, h.rolling, dt);
    const Vec3    nxf    = cross(c.n, f_t);
    ContactResult r;
    r.force    = c.n * nf.force + f_t;
    r.torque_i = -c.arm_i * nxf + m_roll;
    r.torque_j = -c.arm_j * nxf - m_roll;
    if constexpr (Twisting::active) {
      const Vec3 m_twist = Twisting::template torque<ContactLaw>(p, c, nf, h.twist, dt);
      r.torque_i += m_twist;
      r.torque_j -= m_twist;
    }
    r.normal = nf.force;
    r.radius = nf.radius;
    return r;
  }

  /// A pair within reach: in contact (in_contact), or only van der Waals acts and the history is
  /// cleared.
  /// Branch free like the roles: both sides are computed, the lane selects.
  template <class P>
  [[nodiscard, gnu::always_inline]] static ContactResult
  evaluate_reaching(const P& p, const ContactState& c, ContactHistory& h, double dt, double a) {
    const bool contact = in_contact(p, c);
    // Out of contact the roles run on xi = 0 (finite everywhere) and their result is dropped.
    ContactResult r = evaluate_contact(p, c, h, dt, contact ? c.overlap : 0.0, a);
    h.spring        = select(contact, h.spring, Vec3{});
    h.rolling       = select(contact, h.rolling, Vec3{});
    h.twist         = contact ? h.twist : 0.0;
    double f_vdw    = 0;
    if constexpr (VanDerWaals::active)
      f_vdw = VanDerWaals::force(p, -c.overlap, c.r_star);
    r.force    = select(contact, r.force, c.n * f_vdw);
    r.torque_i = select(contact, r.torque_i, Vec3{});
    r.torque_j = select(contact, r.torque_j, Vec3{});
    r.normal   = contact ? r.normal : f_vdw;
    r.radius   = contact ? r.radius : 0.0;
    r.contact  = contact;
    return r;
  }
};

} // namespace pulvis::dem
