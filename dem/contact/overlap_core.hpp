#pragma once
/// @file overlap_core.hpp
/// @brief The stiff core of a soft contact: beyond an onset depth the overlap is resisted by the
/// stiffest spring the time step integrates, in place of the real material it stands for.
///
/// Reduced-stiffness DEM (E_sim far below E_real: the chapter's E0* = 1e4 Pa for PA12 of about
/// 1.7 GPa) keeps bulk behaviour while overlaps stay small (Lommen et al., Powder Technol. 254,
/// 382 (2014); Yan et al., Powder Technol. 270, 278 (2015)). A wall on a prescribed path (a
/// blade, a roller) is not limited by contact forces: it can drive a soft particle into the plate
/// or its neighbours far beyond small-strain Hertz (a/R* -> 1), where a real particle carries the
/// load at a tiny overlap and is pushed aside or rolls out. An elastic sphere itself stiffens
/// beyond Hertz at large compression (Tatara, J. Eng. Mater. Technol. 113, 285 (1991)). So,
/// beyond the onset xi_on the contact gains a linear spring-dashpot
///
///   F_core = m* (w_c^2 s + eta_c w_c xi_dot [s > 0]),   s = max(0, xi - xi_on),
///   xi_on  = onset * max_overlap_fraction * l,          w_c = 2 pi / (N dt),
///
/// added to the normal force of the scene's law (its damping, friction limit and rolling take the
/// sum). l is the length the run's depth limit measures against (the smaller particle's size, a
/// clump's volume-equivalent radius: pair_depth_scale), so the core starts at a fixed fraction of
/// the way to the depth at which the run stops. Its stiffness m* w_c^2 is the stiffest a contact
/// of reduced mass m* can have and still be integrated: a period of N steps (default 20, w_c dt
/// = 0.31, six times inside velocity Verlet's bound w dt < 2, which leaves room for a clump's
/// rotation lowering its effective mass and for several cores on one particle). It is far
/// softer than the real material (at the chapter's scale 1e3-1e4 times) and much stiffer than
/// the soft law at the onset (10-30 times), so a squeeze meets a force that rises steeply before
/// the depth limit and the powder ahead gives way. A smaller step stiffens it (w_c ~ 1/dt).
/// eta_c is the linear spring-dashpot's damping for the pair's restitution target
/// (damping_ratio_for, restitution.hpp): a squeezed particle does not ring on its core.
/// With E*(T) softening the core softens by the same factor f (its spring m* w_c^2 f, its
/// dashpot by sqrt(f): the real material softens too). Elastic energy stored: m* w_c^2 s^2 / 2. A
/// contact shallower than xi_on is bit for bit the law without the core (s = 0 adds exactly 0).

#include "dem/contact/contact_state.hpp"

#include <limits>
#include <numbers>

namespace pulvis::dem {

/// The scene's choice (contact.core): the onset as a fraction of the depth limit, the spring's
/// period in steps; off: no core (onset infinite, no spring). A scene has the core unless it says
/// `core: off` (dem/io/scene.cpp); built in code, a solver has none unless enabled.
struct OverlapCoreSettings {
  bool   enabled          = false;
  double onset            = 0.5;  ///< xi_on / (max_overlap_fraction l) [-], in (0, 1)
  double steps_per_period = 20.0; ///< N: the core spring's period in time steps [-], >= 10
};

/// What a contact law reads of the core (CommonPairParams::core).
struct OverlapCore {
  /// xi_on / l: onset * max_overlap_fraction [-] (infinite: no core).
  double onset = std::numeric_limits<double>::infinity();
  double w_dt  = 0; ///< w_c dt = 2 pi / N [-] (0: no core)
  double eta   = 0; ///< eta_c: damping of the core spring [-]
};

/// F_core [N] of a contact at overlap xi closing at xi_dot, depth scale l, reduced mass m*.
[[nodiscard, gnu::always_inline]] inline double overlap_core_force(const OverlapCore& core,
                                                                   double xi, double xi_dot,
                                                                   double l, double m_star,
                                                                   double dt) {
  const double s = clip_at_zero(xi - core.onset * l);
  const double w = core.w_dt / dt;
  return m_star * w * (w * s + core.eta * xi_dot * (s > 0 ? 1.0 : 0.0));
}

/// Elastic energy [J] stored in the core at overlap xi.
[[nodiscard]] inline double overlap_core_energy(const OverlapCore& core, double xi, double l,
                                                double m_star, double dt) {
  const double s = clip_at_zero(xi - core.onset * l);
  const double w = core.w_dt / dt;
  return 0.5 * m_star * w * w * s * s;
}

/// The core of the scene's settings, for a depth limit max_overlap_fraction and a pair's
/// restitution target e (eta from restitution.hpp's linear spring-dashpot).
[[nodiscard]] OverlapCore make_overlap_core(const OverlapCoreSettings& s,
                                            double max_overlap_fraction, double restitution);

} // namespace pulvis::dem
