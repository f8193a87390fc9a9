#pragma once
/// @file hamaker.hpp
/// @brief Van der Waals role: the non-bonded Hamaker attraction of two spheres that do not touch
/// (Hamaker, Physica 4, 1058 (1937), in the Derjaguin limit s << R*), as Parteli et al., Sci.
/// Rep. 4, 6227 (2014) add it to JKR for fine glass powders:
///   F = -A R* / (6 s^2)        for s_min <= s < s_max,
///   F = -A R* / (6 s_min^2)    for 0 < s < s_min (regularised: no singularity at contact),
///   F = 0                      for s >= s_max,
/// s the surface gap (-xi), A the pair's Hamaker constant, negative = attractive. It acts only on
/// pairs that are not in contact: inside a contact the normal law (JKR, DMT) carries adhesion.
/// A wall is a sphere of infinite radius (R* = R of the particle). The cut-off makes the force
/// jump by A R*/(6 s_max^2) at s_max; choose s_max where that is negligible (docs/cohesion.md).
/// The neighbour list and the wall search reach s_max beyond contact (contact_law.hpp, reach).
///
/// Stored energy (energy()): the potential of the force, minus its work from s out to s_max,
///   U(s) = -(A R*/6) (1/s - 1/s_max)                          s_min <= s < s_max,
///   U(s) = -(A R*/6) (1/s_min - 1/s_max + (s_min - s)/s_min^2)  0 <= s < s_min,
///   U(s) = 0                                                  s >= s_max,
/// so dU/ds = -F and U = 0 for pairs beyond the cut-off (the Derjaguin-limit sphere-sphere
/// potential -A R*/(6 s) of Hamaker 1937 and Israelachvili, 3rd ed., ch. 13, regularised below
/// s_min as the force is, and shifted to vanish at s_max). The
/// force is a function of the gap alone, so U is continuous at s_max although F jumps there: the
/// cut-off dissipates nothing, it only costs velocity Verlet an O(F(s_max) v dt) error at each
/// crossing. A touching pair keeps U(0) (Solver::energies), so a Hertz or DMT contact that
/// reached contact through the gap has U(0) + U_contact(xi), continuous at touch as well.
///
/// Mixing: A = sqrt(A_a A_b) (Israelachvili, Intermolecular and Surface Forces, 3rd ed., eq.
/// 13.17); s_min and s_max: the larger of the two materials' values.

#include "dem/contact/material_key.hpp"
#include "dem/contact/restitution.hpp"

#include "base/scene_node.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

namespace pulvis::dem {

struct HamakerVanDerWaals {
  static constexpr std::string_view name = "hamaker";
  static constexpr std::string_view description =
      "non-contact van der Waals A R*/(6 s^2), s_min..s_max (Hamaker 1937)";
  static constexpr bool active = true;
  /// The Derjaguin-limit force of two spheres, with the Hertzian contact laws.
  static constexpr std::string_view requirement =
      "needs a Hertzian normal law (`hertz`, `jkr`, `dmt`)";
  template <class Law> static constexpr bool compatible() {
    return Law::normal_type::exponent == ElasticExponent::hertz;
  }
  static constexpr double kDefaultMinGap = 0.4e-9; ///< s_min [m] (Parteli et al. 2014)

  struct Params {
    double hamaker     = 0; ///< A [J]
    double vdw_min_gap = 0; ///< s_min [m]
    double vdw_cutoff  = 0; ///< s_max [m]
  };

  static constexpr MaterialKey material_keys[] = {
      // Real solids have A = 1e-21 .. 5e-19 J (Israelachvili, Intermolecular and Surface Forces,
      // 3rd ed., table 13.2): a thousand times the largest is surely a unit slip, refused.
      {"hamaker_constant", Range{0.0, 1e-16},
       "A [J]; pair sqrt(A_a A_b) (default 0: no van der Waals force; real solids 1e-21 .. "
       "5e-19 J)",
       nullptr},
      {"vdw_min_gap", Range::positive(),
       "s_min [m], the force is constant below it (default 0.4e-9)", nullptr},
      {"vdw_cutoff", Range::positive(),
       "s_max [m], no force beyond it (required with hamaker_constant)", nullptr},
  };

  static void check_material(const SceneNode& n, const Material& m) {
    if (m.property("hamaker_constant", 0.0) > 0 && !n.has("vdw_cutoff"))
      n.fail("hamaker_constant", "the van der Waals force needs its cut-off: give vdw_cutoff [m] "
                                 "(the gap beyond which the force is zero, e.g. 100e-9)");
    if (n.has("vdw_cutoff") &&
        m.property("vdw_cutoff", 0.0) <= m.property("vdw_min_gap", kDefaultMinGap))
      n.fail("vdw_cutoff", "must exceed vdw_min_gap (default 0.4e-9 m)");
  }

  template <class Law, class P> static void mix(const Material& a, const Material& b, P& p) {
    p.hamaker =
        std::sqrt(a.property("hamaker_constant", 0.0) * b.property("hamaker_constant", 0.0));
    p.vdw_min_gap = std::max(a.property("vdw_min_gap", kDefaultMinGap),
                             b.property("vdw_min_gap", kDefaultMinGap));
    p.vdw_cutoff  = p.hamaker > 0
                        ? std::max(a.property("vdw_cutoff", 0.0), b.property("vdw_cutoff", 0.0))
                        : 0.0;
  }

  /// Normal force [N] (< 0: attraction) at surface gap s > 0.
  template <class P>
  [[nodiscard, gnu::always_inline]] static double force(const P& p, double s, double r_star) {
    const double g = s > p.vdw_min_gap ? s : p.vdw_min_gap;
    const double f = -p.hamaker * r_star / (6 * g * g);
    return s < p.vdw_cutoff ? f : 0.0;
  }
  /// Stored energy [J] (<= 0) of the gap s >= 0 (file comment): minus the work of force() from s
  /// out to the cut-off, zero beyond it.
  template <class P> [[nodiscard]] static double energy(const P& p, double s, double r_star) {
    if (!(s < p.vdw_cutoff) || p.hamaker == 0)
      return 0.0;
    const double g   = s > p.vdw_min_gap ? s : p.vdw_min_gap;
    const double lin = s < p.vdw_min_gap ? (p.vdw_min_gap - s) / (p.vdw_min_gap * p.vdw_min_gap)
                                         : 0.0; // the constant force below s_min
    return -p.hamaker * r_star / 6 * (1 / g - 1 / p.vdw_cutoff + lin);
  }
  /// Largest attraction [N] (at gaps below s_min), returned positive.
  template <class P> [[nodiscard]] static double max_force(const P& p, double r_star) {
    return p.vdw_cutoff > p.vdw_min_gap ? p.hamaker * r_star / (6 * p.vdw_min_gap * p.vdw_min_gap)
                                        : 0.0;
  }
  /// How far beyond contact the force reaches [m].
  template <class P> [[nodiscard]] static double reach(const P& p) { return p.vdw_cutoff; }

  template <class P> static void report(const P& p, double r, double, PairReport& out) {
    out.push_back({"hamaker_constant_J", "A", p.hamaker});
    out.push_back({"vdw_min_gap_m", "s_min", p.vdw_min_gap});
    out.push_back({"vdw_cutoff_m", "s_max", p.vdw_cutoff});
    if (r > 0)
      out.push_back({"vdw_force_at_min_gap_mean_size_N", "F_vdW(s_min)",
                     p.hamaker * 0.5 * r / (6 * p.vdw_min_gap * p.vdw_min_gap)});
  }
};

} // namespace pulvis::dem
