#pragma once
/// @file damping_limit.hpp
/// @brief The largest contact damping the time step integrates: a dashpot may stop the relative
/// motion of a contact within a step, never reverse it.
///
/// The damping of the contact laws is explicit: a dashpot c on a contact whose effective mass is
/// m_eff changes the relative velocity of a step by the factor 1 - c dt / m_eff (velocity
/// Verlet's half-step velocity), so beyond c dt / m_eff = 1 it reverses the relative velocity
/// every step and beyond 2 the reversal grows without bound: a period-2 oscillation that no
/// physics drives. The viscoelastic dashpot c = A k grows with the stiffness k = 2 E* a, so a
/// contact pressed deep (a squeeze under a blade) or a light body reaches it at a step the
/// elastic contact resolves well. A clump is lighter at a contact than its mass: a force at a
/// sub-sphere off the centre of mass also turns the body, 1/m_eff = 1/M + (c x n)^T I^-1 (c x n)
/// (contact_mass_fraction, clump_shape.hpp: at least a fraction f of M; for the PA12 shapes of
/// cases/shapes/pa12_mix, f = 0.4). With that fraction the limits are
///
///   c_n <= kappa f m* / dt,     gamma_t <= kappa (2/7) f m* / dt,
///
/// m* the contact's reduced mass (of the bodies), 2/7 the tangential effective mass of a sphere at
/// its surface (m_t = 2/7 m, rolling without slipping), kappa = 0.5 by default: each contact
/// alone stops its relative motion in no fewer than two steps, and up to four such contacts on
/// one body remain stable. A contact below its limit is bit for bit the law without it; one
/// above it is the critically damped contact of the step's resolution (it was not resolved).
/// Where the limit acts, the dissipation it leaves out is the part that would have reversed the
/// motion, so the energy balance holds (the damping work is what the dashpot does).

#include <limits>

namespace pulvis::dem {

/// The scene's choice (contact.damping_limit): off, or kappa. A scene has it unless it says
/// `damping_limit: off` (dem/io/scene.cpp); built in code, a solver has none unless enabled.
struct DampingLimitSettings {
  bool   enabled  = false;
  double fraction = 0.5; ///< kappa [-], in (0, 1]
  /// f: the smallest fraction of a body's mass a contact moves, over the scene's templates
  /// (contact_mass_fraction; 1 for spheres).
  double mass_fraction = 1;
};

/// What a contact law reads of the limit (CommonPairParams::damping_limit): the largest c dt / m*
/// of the normal and of the tangential dashpot (infinite: no limit).
struct DampingLimit {
  double normal     = std::numeric_limits<double>::infinity();
  double tangential = std::numeric_limits<double>::infinity();
};

[[nodiscard]] inline DampingLimit make_damping_limit(const DampingLimitSettings& s) {
  if (!s.enabled)
    return {};
  return {s.fraction * s.mass_fraction, s.fraction * s.mass_fraction * 2.0 / 7.0};
}

/// The dashpot c [N s/m] limited to `limit` m* / dt (branch free).
[[nodiscard, gnu::always_inline]] inline double limited_damping(double c, double limit,
                                                                double m_star, double dt) {
  const double most = limit * m_star / dt;
  return c < most ? c : most;
}

} // namespace pulvis::dem
