#pragma once
/// @file contact_state.hpp
/// @brief What every contact model sees and returns: the geometry and kinematics of one contact,
/// its history, and the intermediate and final results of the roles.
///
/// Conventions: n points from j to i; the overlap xi > 0; xi_dot = d xi/dt > 0 while approaching;
/// a wall is partner j with infinite mass and inertia (arm_j = 0, inv_inertia_sum = 1/I_i).

#include "base/vec3.hpp"

#include <cmath>
#include <limits>

namespace pulvis::dem {

/// Geometry and kinematics of one contact, seen from particle i (partner j, or a wall).
struct ContactState {
  Vec3   n;                   ///< unit normal pointing from j to i
  double overlap = 0;         ///< xi > 0 [m]
  double r_star  = 0;         ///< reduced radius [m]
  double m_star  = 0;         ///< reduced mass [kg]
  double arm_i   = 0;         ///< distance from centre of i to the contact point [m]
  double arm_j   = 0;         ///< same for j (0 for a wall)
  Vec3   v_rel;               ///< velocity of i relative to j at the contact point [m/s]
  Vec3   omega_rel;           ///< w_i - w_j [rad/s]
  double inv_inertia_sum = 0; ///< 1/I_i + 1/I_j [1/(kg m^2)] (1/I_i for a wall)
  /// The length the run's depth limit measures this contact against [m] (pair_depth_scale; a
  /// wall's: the particle's size); the stiff core starts at a fraction of it (overlap_core.hpp).
  /// Infinite where no kernel sets it: no core.
  double depth_scale = std::numeric_limits<double>::infinity();
  /// The contact existed at the previous step. Only laws that act beyond contact read it: an
  /// adhesive contact, once formed, holds down to a negative overlap (its break, jkr.hpp).
  bool bonded = false;
};

/// History of one contact as the contact law sees it, one entry per role that keeps one (zero
/// while unused). Walls store it as it is; a pair list stores the PairHistory part for every
/// listed pair and the twist apart, only for a law with twisting (NeighborList::keep_twist), so
/// that a scene without it does not carry the 8 bytes per pair.
struct ContactHistory {
  Vec3   spring;    ///< tangential spring s [m]
  Vec3   rolling;   ///< elastic-plastic rolling torque [N m]
  double twist = 0; ///< twisting spring: relative spin angle about n [rad]
};

/// The part of ContactHistory a pair list keeps for every listed pair (48 bytes).
struct PairHistory {
  Vec3 spring;  ///< tangential spring s [m]
  Vec3 rolling; ///< elastic-plastic rolling torque [N m]
};

/// The elastic part of the normal force (the normal role's result).
struct ElasticForce {
  double force     = 0; ///< F_el [N] (may be < 0 before the clip)
  double stiffness = 0; ///< tangent stiffness k = dF_el/dxi [N/m]
  double k_t       = 0; ///< tangential stiffness [N/m]
  double radius    = 0; ///< contact radius a [m]
  /// Pull-off force F_c of an adhesive law [N] (0 without adhesion): friction and rolling limits
  /// use the load |F_n + 2 F_c| (Thornton 1991; as LAMMPS `pair granular` jkr/dmt).
  double adhesion = 0;
};

/// The dashpots of a contact as a law applies them at one step [N s/m]: normal c_n and tangential
/// gamma_t, the damping limit included (damping_limit.hpp).
struct Dashpots {
  double normal     = 0;
  double tangential = 0;
};

/// Normal force and the stiffness and damping the other roles derive from it.
struct NormalForce {
  double force     = 0; ///< F_n [N] (>= 0 without adhesion)
  double load      = 0; ///< |F_n + 2 F_c|: the load that limits friction and rolling [N]
  double stiffness = 0; ///< tangent stiffness dF_el/dxi [N/m]
  double k_t       = 0; ///< tangential stiffness [N/m]
  double gamma_t   = 0; ///< tangential damping [N s/m]
  double radius    = 0; ///< contact radius a [m]
};

/// What a contact does to i (j receives -force and torque_j).
struct ContactResult {
  Vec3   force;      ///< on i [N]
  Vec3   torque_i;   ///< on i [N m]
  Vec3   torque_j;   ///< on j [N m]
  double normal = 0; ///< F_n [N] (>= 0 without adhesion; 0 for a non-contact force)
  double radius = 0; ///< contact radius a [m], for conduction (0 when not in contact)
  /// In contact after this step (always, for a law without adhesion or non-contact forces: it is
  /// only evaluated on touching pairs).
  bool contact = true;
};

/// h rotated into the plane normal to the unit n, keeping its length (zero stays zero). Branch
/// free: if h or its projection is zero the projection is returned unscaled (Luding, Granul.
/// Matter 10, 235 (2008), eq. 17).
[[nodiscard]] inline Vec3 rotate_into_plane(const Vec3& h, const Vec3& n) {
  const double len2 = norm2(h);
  const Vec3   t    = h - n * dot(h, n);
  const double now2 = norm2(t);
  const bool   keep = (len2 > 0) & (now2 > 0);
  return select(len2 > 0, t, h) * (keep ? std::sqrt(len2 / (now2 > 0 ? now2 : 1.0)) : 1.0);
}

/// max(0, x) as std::max(0.0, x) gives it (NaN gives 0), as a select.
[[nodiscard]] inline double clip_at_zero(double x) {
  return 0.0 < x ? x : 0.0;
}

} // namespace pulvis::dem
