#pragma once
/// @file viscoelastic_damping.hpp
/// @brief Damping role: viscoelastic Hertz damping (Brilliantov et al., PRE 53, 5382 (1996)).
///
///   F_n = F_el + A k xi_dot,  k = 2 E* a,  tangential damping gamma_t = A k_t,
/// which is Brilliantov's form F = (4/3) E* sqrt(R*) (xi^(3/2) + (3/2) A xi^(1/2) xi_dot).
/// The restitution then depends on impact speed and size (Mueller & Poeschel, PRE 84, 021302
/// (2011); the Pade form of restitution.hpp). A per pair: the mean of given constants, or derived
/// from the pair's target restitution (mean of the two targets) at the mean reference speed, for
/// two spheres of the larger reference diameter made of the lighter material, colliding with the
/// pair's E*: A is then a property of the pair, every other size and speed follows from the
/// physics. A sphere hitting a wall of the same pair dissipates less (its reduced radius and mass
/// are larger): its restitution is about that of beta / 2^(1/5). Only with the Hertzian normal
/// laws (the theory is Hertzian): with JKR and DMT, k = 2 E* a at the adhesive contact radius,
/// as Brilliantov et al., PRE 76, 051302 (2007) damp the JKR contact; A stays the pair's
/// constant (from the Hertz restitution target, or given).

#include "dem/contact/effective_moduli.hpp"
#include "dem/contact/material_key.hpp"
#include "dem/contact/models/dmt.hpp"
#include "dem/contact/models/hertz.hpp"
#include "dem/contact/models/jkr.hpp"
#include "dem/contact/restitution.hpp"

#include "base/error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string_view>
#include <type_traits>

namespace pulvis::dem {

struct ViscoelasticDamping {
  static constexpr std::string_view name        = "viscoelastic";
  static constexpr std::string_view description = "viscoelastic Hertz (Brilliantov et al. 1996)";
  static constexpr std::string_view requirement =
      "needs a Hertzian normal law (`hertz`, `jkr`, `dmt`)";
  template <class Law> static constexpr bool compatible() {
    using N = typename Law::normal_type;
    return std::is_same_v<N, Hertz> || std::is_same_v<N, Jkr> || std::is_same_v<N, Dmt>;
  }

  struct Params {
    double a_visc = 0; ///< viscoelastic damping constant A [s]
  };

  static constexpr MaterialKey material_keys[] = {
      {"restitution", Range{0.0, 1.0, true, false},
       "target normal restitution at restitution_speed and restitution_diameter [-]",
       [](Material& m) -> double& { return m.damping.restitution; }},
      // Bounded where the damping constant A of the target is still a finite number (a diameter
      // of 1e-300 m or a speed of 1e300 m/s gave A = nan and reports of -nan and inf).
      {"restitution_speed", Range{0.0, 1e3, true, false},
       "impact speed of the target [m/s] (default 0.1)",
       [](Material& m) -> double& { return m.damping.reference_speed; }},
      {"restitution_diameter", Range{1e-9, 1.0}, "particle diameter of the target [m]",
       [](Material& m) -> double& { return m.damping.reference_diameter; }},
      {"damping_constant", Range::non_negative(), "A [s], instead of a restitution target",
       [](Material& m) -> double& { return m.damping.constant_a; }},
  };

  static void check_material(const SceneNode& n, const Material& m) {
    if (n.has("restitution") && n.has("damping_constant"))
      n.fail("damping_constant", "give either restitution or damping_constant, not both");
    if (m.damping.restitution > 0 && m.damping.reference_diameter <= 0)
      n.fail("restitution", "viscoelastic damping derives A from the restitution at a reference "
                            "pair: also give restitution_diameter [m] (and restitution_speed "
                            "[m/s])");
  }

  [[nodiscard]] static double pair_constant(const Material& a, const Material& b) {
    const bool given_a = a.damping.constant_a >= 0, given_b = b.damping.constant_a >= 0;
    if (given_a && given_b)
      return 0.5 * (a.damping.constant_a + b.damping.constant_a);
    if (given_a || given_b)
      return given_a ? a.damping.constant_a : b.damping.constant_a;
    if (a.damping.restitution <= 0 && b.damping.restitution <= 0)
      return 0;
    const double e = 0.5 * ((a.damping.restitution > 0 ? a.damping.restitution : 1.0) +
                            (b.damping.restitution > 0 ? b.damping.restitution : 1.0));
    const double d = std::max(a.damping.reference_diameter, b.damping.reference_diameter);
    PULVIS_CHECK(d > 0,
                 "materials '{}', '{}': a restitution target for viscoelastic damping needs a "
                 "reference diameter",
                 a.name, b.name);
    const double v    = 0.5 * (a.damping.reference_speed + b.damping.reference_speed);
    const double rho  = std::min(a.density, b.density);
    const double mass = rho * std::numbers::pi * d * d * d / 6;
    return viscoelastic_constant_for(e, v, effective_youngs(a, b), d / 4, mass / 2);
  }
  template <class Law, class P> static void mix(const Material& a, const Material& b, P& p) {
    p.a_visc = pair_constant(a, b);
  }

  /// Damping coefficient [N s/m] of a spring of stiffness k: A k.
  template <class P>
  [[nodiscard]] static double coefficient(const P& p, double k, double /*m_star*/) {
    return p.a_visc * k;
  }

  /// For `pulvis check`: A, and the restitution of two particles of radius r and mass m at 0.1 m/s.
  template <class P> static void report(const P& p, double r, double m, PairReport& out) {
    out.push_back({"damping_constant_s", "A", p.a_visc});
    if (r > 0)
      out.push_back({"restitution_at_0.1_m_per_s_mean_size", "e(0.1 m/s)",
                     viscoelastic_restitution(p.a_visc, p.e_star, 0.5 * r, 0.5 * m, 0.1)});
  }
};

} // namespace pulvis::dem
