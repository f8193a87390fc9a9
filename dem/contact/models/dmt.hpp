#pragma once
/// @file dmt.hpp
/// @brief Normal role: DMT adhesion (Derjaguin, Muller & Toporov, J. Colloid Interface Sci. 53,
/// 314 (1975)): a Hertz contact plus a constant pull while the spheres overlap,
///   F_el = (4/3) E* sqrt(R*) xi^(3/2) - 2 pi w R*,  xi >= 0,
/// a = sqrt(R* xi), k = 2 E* a, k_t = 8 G* a as for Hertz; no hysteresis (the contact ends at
/// xi = 0, where the pull drops to zero). The pull-off force is 2 pi w R* (4/3 of JKR's); friction
/// and rolling are limited by |F_n + 2 * 2 pi w R*| (as LAMMPS `dmt`). The simpler alternative to
/// JKR, for stiff, small or weakly adhesive contacts (Tabor parameter << 1). w: adhesion.hpp.

#include "dem/contact/models/adhesion.hpp"
#include "dem/contact/models/hertz.hpp"

#include <cmath>
#include <numbers>
#include <string_view>

namespace pulvis::dem {

struct Dmt : Adhesion {
  static constexpr std::string_view name             = "dmt";
  static constexpr std::string_view description      = "Hertz + constant pull 2 pi w R* (DMT 1975)";
  static constexpr ElasticExponent  exponent         = ElasticExponent::hertz;
  static constexpr bool             rayleigh_limited = true;
  static constexpr bool             adhesive         = true;

  /// Largest attraction of a contact: the constant pull [N].
  template <class P> [[nodiscard]] static double pull_off(const P& p, double r_star) {
    return 2 * std::numbers::pi * p.w_adhesion * r_star;
  }
  /// The contact ends where it began.
  template <class P> [[nodiscard]] static double break_overlap(const P&, double) { return 0; }
  /// A formed contact holds while the spheres overlap.
  template <class P> [[nodiscard]] static bool holds(const P&, double xi, double) { return xi > 0; }

  template <class P>
  [[nodiscard, gnu::always_inline]] static ElasticForce elastic(const P& p, double xi,
                                                                double r_star) {
    const double pull = 2 * std::numbers::pi * p.w_adhesion * r_star;
    ElasticForce e    = Hertz::elastic(p, xi > 0 ? xi : 0.0, r_star);
    e.force -= pull;
    e.adhesion = pull;
    return e;
  }
  /// Stored energy of a contact at xi >= 0: Hertz's minus the work of the constant pull,
  ///   U = (8/15) E* sqrt(R*) xi^(5/2) - 2 pi w R* xi   (dU/dxi = F_el; U = 0 at touch).
  /// No hysteresis: the force is a function of xi alone (no pull at xi < 0), so U is continuous
  /// at xi = 0 and a cycle dissipates only what the dashpots take; the jump of the force by
  /// 2 pi w R* at touch costs velocity Verlet an O(2 pi w R* v dt) error at each crossing.
  template <class P> [[nodiscard]] static double energy(const P& p, double xi, double r_star) {
    return Hertz::energy(p, xi, r_star) - 2 * std::numbers::pi * p.w_adhesion * r_star * xi;
  }
  [[nodiscard]] static double contact_time(const Material& a, const Material& b, double m_star,
                                           double r_star, double speed, double stiffening) {
    return Hertz::contact_time(a, b, m_star, r_star, speed, stiffening);
  }
  template <class P> static void report(const P& p, double r, double m, PairReport& out) {
    Adhesion::report(p, r, m, out);
    if (r > 0)
      out.push_back({"dmt_pull_off_force_mean_size_N", "F_dmt",
                     2 * std::numbers::pi * p.w_adhesion * 0.5 * r});
  }
};

} // namespace pulvis::dem
