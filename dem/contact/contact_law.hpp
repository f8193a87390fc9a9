#pragma once
/// @file contact_law.hpp
/// @brief A contact law: one model per role, composed at compile time.
///
/// evaluate() runs the roles in order on one contact (the pair kernel and the walls call the same
/// function): the normal model's elastic force F_el, stiffness k, tangential stiffness k_t and
/// contact radius a; the damping model's coefficients c(k) and c(k_t) give
///   F_n = max(0, F_el + c(k) xi_dot),  gamma_t = c(k_t)
/// (clipped at zero: a contact never pulls without adhesion, and it ends when the force returns to
/// zero, as the restitution formulas of restitution.hpp assume); then the tangential force, the
/// rolling torque and the twisting torque. Every model is branch free, so that the whole law
/// vectorises across contacts (pair_kernel.hpp).

#include "dem/contact/contact_state.hpp"
#include "dem/contact/model_list.hpp"

namespace pulvis::dem {

template <class Normal, class Damping, class Tangential, class Rolling, class Twisting>
struct ContactLaw {
  using normal_type     = Normal;
  using damping_type    = Damping;
  using tangential_type = Tangential;
  using rolling_type    = Rolling;
  using twisting_type   = Twisting;
  /// The models in the order of ContactRoles.
  using models = TypeList<Normal, Damping, Tangential, Rolling, Twisting>;

  /// Force and torques of one contact; updates its history.
  template <class P>
  [[nodiscard, gnu::always_inline]] static ContactResult evaluate(const P& p, const ContactState& c,
                                                                  ContactHistory& h, double dt) {
    const double       xi_dot = -dot(c.v_rel, c.n);
    const ElasticForce e      = Normal::elastic(p, c.overlap, c.r_star);
    NormalForce        nf;
    nf.force     = clip_at_zero(e.force + Damping::coefficient(p, e.stiffness, c.m_star) * xi_dot);
    nf.stiffness = e.stiffness;
    nf.k_t       = e.k_t;
    nf.gamma_t   = Damping::coefficient(p, e.k_t, c.m_star);
    nf.radius    = e.radius;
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
};

} // namespace pulvis::dem
