#pragma once
/// @file jkr.hpp
/// @brief Normal role: JKR adhesion (Johnson, Kendall & Roberts, Proc. R. Soc. A 324, 301 (1971)),
/// with hysteresis and a displacement-controlled break.
///
/// With w the pair's work of adhesion (w = 2 gamma for like solids), the contact radius a and the
/// overlap xi are related by
///   xi = a^2/R* - sqrt(2 pi w a / E*),
///   F_el = 4 E* a^3/(3 R*) - sqrt(8 pi w E* a^3),
/// a0^3 = 9 pi w R*^2/(2 E*) (zero load), pull-off force F_c = (3/2) pi w R* (the force minimum).
/// a(xi) is the positive root of the quartic a^4 - 2 R* xi a^2 - (2 pi w R*^2/E*) a + R*^2 xi^2,
/// solved in closed form (Ferrari; the form of Parteli et al., Sci. Rep. 4, 6227 (2014)); its
/// discriminant Q^2/4 + P^3/27 = c1^2 (R*^3 xi^3/27 + c1^2/256) vanishes exactly at the break xi_c,
/// so it is clamped at zero against round-off, and xi = 0 needs no special case (U > 0 there,
/// unless w = 0, where a = 0 is selected).
///
/// Hysteresis: a contact forms when the spheres touch (xi >= 0; F jumps to -(8/9) F_c there) and
/// holds while xi > xi_c = -(3/4) (pi^2 w^2 R*/E*^2)^(1/3), the displacement-controlled
/// separation (a = a0/36^(1/3), F = -(5/9) F_c), where it snaps. LAMMPS `jkr` breaks earlier, at
/// the force minimum (xi = -(3 pi^2 w^2 R*/(64 E*^2))^(1/3) ~ 0.48 xi_c); the energy lost per
/// cycle differs accordingly (docs/cohesion.md). Friction and rolling are limited by
/// |F_n + 2 F_c| (Thornton, J. Phys. D 24, 1942 (1991)). Damping: the viscoelastic role with
/// k = 2 E* a (a the JKR contact radius), not the tangent of the adhesive curve, which changes
/// sign and diverges at xi_c (LAMMPS #4180 is the failure that avoids). k_t = 8 G* a (Mindlin).
///
/// Pair w from the materials' surface energies: w = 2 sqrt(gamma_a gamma_b) (Girifalco & Good,
/// J. Phys. Chem. 61, 904 (1957), interaction parameter 1), so w = 2 gamma for like materials.

#include "dem/contact/cube_root.hpp"
#include "dem/contact/models/adhesion.hpp"

#include <algorithm>

#include <cmath>
#include <numbers>
#include <string_view>

namespace pulvis::dem {

struct Jkr : Adhesion {
  static constexpr std::string_view name = "jkr";
  static constexpr std::string_view description =
      "JKR adhesion, break at xi_c (Johnson et al. 1971)";
  static constexpr ElasticExponent exponent         = ElasticExponent::hertz;
  static constexpr bool            rayleigh_limited = true;
  static constexpr bool            adhesive         = true;
  /// The contact radius is solved for first (ContactLaw::radius_first).
  static constexpr bool radius_first = true;

  /// Contact radius at overlap xi (xi >= xi_c; above, the clamp gives a(xi_c)).
  [[nodiscard, gnu::always_inline]] static double contact_radius(double xi, double r_star, double w,
                                                                 double e_star) {
    const double c0 = r_star * r_star * xi * xi;
    // w / E* first: one division per material pair, which a block of one pair hoists.
    const double c1 = -2 * std::numbers::pi * (w / e_star) * r_star * r_star;
    const double c2 = -2 * r_star * xi;
    const double pp = -c2 * c2 / 12 - c0;
    const double q  = -c2 * c2 * c2 / 108 + c0 * c2 / 3 - c1 * c1 / 8;
    const double d  = q * q / 4 + pp * pp * pp / 27;
    const double u  = cube_root(-q / 2 + std::sqrt(d > 0 ? d : 0.0));
    // u = 0 (and then pp = c1 = 0) only without adhesion at xi = 0: a = 0 there.
    const double s  = -5 * c2 / 6 + u - (u > 0 ? pp / (3 * u) : 0.0);
    const double o2 = c2 + 2 * s;
    const double om = std::sqrt(o2 > 0 ? o2 : 0.0);
    const double l  = om > 0 ? c1 / (2 * om) : 0.0;
    const double r  = om * om - 4 * (c2 + s + l);
    return 0.5 * (om + std::sqrt(r > 0 ? r : 0.0));
  }

  /// Largest attraction of a contact: the force minimum -F_c [N] (returned positive).
  template <class P> [[nodiscard]] static double pull_off(const P& p, double r_star) {
    return 1.5 * std::numbers::pi * p.w_adhesion * r_star;
  }
  /// A formed contact holds at overlap xi: xi > xi_c, compared as cubes (xi^3 > xi_c^3, both
  /// sides odd and increasing), which needs no cube root per contact.
  template <class P>
  [[nodiscard, gnu::always_inline]] static bool holds(const P& p, double xi, double r_star) {
    constexpr double k = 27.0 / 64.0 * std::numbers::pi * std::numbers::pi;
    return xi * xi * xi * (p.e_star * p.e_star) > -k * p.w_adhesion * p.w_adhesion * r_star;
  }
  /// Overlap at which a formed contact breaks (< 0).
  template <class P> [[nodiscard]] static double break_overlap(const P& p, double r_star) {
    return -0.75 * cube_root(std::numbers::pi * std::numbers::pi * p.w_adhesion * p.w_adhesion *
                             r_star / (p.e_star * p.e_star));
  }

  template <class P>
  [[nodiscard, gnu::always_inline]] static double contact_radius(const P& p, double xi,
                                                                 double r_star) {
    return contact_radius(xi, r_star, p.w_adhesion, p.e_star);
  }

  template <class P>
  [[nodiscard, gnu::always_inline]] static ElasticForce elastic(const P& p, double xi,
                                                                double r_star) {
    return elastic_at(p, xi, r_star, contact_radius(p, xi, r_star));
  }
  /// The elastic force at overlap xi whose contact radius a = contact_radius(p, xi, r_star).
  template <class P>
  [[nodiscard, gnu::always_inline]] static ElasticForce elastic_at(const P& p, double xi,
                                                                   double r_star, double a) {
    const double w = p.w_adhesion;
    // F = 4 E* a^3/(3 R*) - sqrt(8 pi w E* a^3), with sqrt(2 pi w a/E*) = a^2/R* - xi from the
    // curve itself: F = 2 E* a (xi - a^2/(3 R*)), one square root fewer per contact. Exact where
    // a solves the quartic (xi >= xi_c, every contact that holds).
    const double f = 2 * p.e_star * a * (xi - a * a / (3 * r_star));
    return {f, 2 * p.e_star * a, 8 * p.g_star * a, a, 1.5 * std::numbers::pi * w * r_star};
  }

  /// Stored energy of a formed contact at overlap xi (xi_c <= xi, negative overlaps included):
  /// the work done on it along the JKR curve from a = 0, elastic plus surface energy,
  ///   U(a) = 8 E* a^5/(15 R*^2) - (4/3) sqrt(2 pi w E*) a^(7/2)/R* + pi w a^2,
  /// a = contact_radius(xi) on the stable branch; dU/dxi = F_el along it (U = int F dxi, with
  /// dxi = (2a/R* - sqrt(pi w/(2 E* a))) da), Hertz's (8/15) E* sqrt(R*) xi^(5/2) for w = 0. The
  /// reference a = 0 is the separated pair (U = 0), so that U is the energy of the contact
  /// against the pair apart (the energy balance of Johnson et al. 1971; Johnson, Contact
  /// Mechanics, 1985, sec. 5.5; Maugis, J. Colloid Interface Sci. 150, 243 (1992), the JKR
  /// limit). With u = U R*/(F_c a0^2):
  ///   at touch, xi = 0, a = (4/9)^(1/3) a0:          u = -4 (18)^(1/3)/45 = -0.232955,
  ///   at the break, xi = xi_c, a = a0/36^(1/3):      u = 6^(2/3)/135     = +0.024459.
  /// The state jumps at both (snap-in: from the pair apart, U = 0, to U(0) < 0; break: from
  /// U(xi_c) > 0 to 0): the jumps are what the hysteresis dissipates, not stored energy, and a
  /// touch-and-break cycle loses their sum, 0.257413 F_c a0^2/R* (the area of the loop,
  /// tests/verification/test_cohesion.cpp). Solver::energies counts U on every formed contact
  /// (the contact history's bonded flag), so that KE + U drops by these jumps and by nothing
  /// else but the dashpots' work (tests/verification/test_energy_audit.cpp).
  template <class P> [[nodiscard]] static double energy(const P& p, double xi, double r_star) {
    const double w = p.w_adhesion;
    const double a = contact_radius(xi, r_star, w, p.e_star);
    return 8 * p.e_star * std::pow(a, 5) / (15 * r_star * r_star) -
           4.0 / 3.0 * std::sqrt(2 * std::numbers::pi * w * p.e_star) * std::pow(a, 3.5) / r_star +
           std::numbers::pi * w * a * a;
  }

  /// Contact time: the shorter of the Hertz impact at `speed` and half a period of the adhesive
  /// neck about its equilibrium a0, where dF/dxi = (6/5) E* a0 (time_step.hpp).
  [[nodiscard]] static double contact_time(const Material& a, const Material& b, double m_star,
                                           double r_star, double speed, double stiffening) {
    const double e_star = stiffening * effective_youngs(a, b);
    const double w      = pair_work_of_adhesion(a, b);
    return std::min(hertz_contact_time(m_star, r_star, e_star, speed),
                    jkr_neck_time(m_star, r_star, e_star, w));
  }

  template <class P> static void report(const P& p, double r, double m, PairReport& out) {
    Adhesion::report(p, r, m, out);
    if (r > 0 && p.w_adhesion > 0) {
      const double r_star = 0.5 * r;
      out.push_back(
          {"jkr_zero_load_radius_mean_size_m", "a0",
           std::cbrt(4.5 * std::numbers::pi * p.w_adhesion * r_star * r_star / p.e_star)});
      out.push_back({"jkr_break_overlap_mean_size_m", "xi_c", break_overlap(p, r_star)});
    }
  }
};

} // namespace pulvis::dem
