#pragma once
/// @file hertz.hpp
/// @brief Normal role: Hertz's elastic sphere contact, with Mindlin's tangential stiffness.
///
///   F_el = (4/3) E* sqrt(R*) xi^(3/2),  a = sqrt(R* xi),  k = dF_el/dxi = 2 E* a,
///   k_t = 8 G* a  (Mindlin, J. Appl. Mech. 16, 259 (1949), no-slip tangential stiffness)
/// (Hertz, J. reine angew. Math. 92, 156 (1881); Johnson, Contact Mechanics (1985), ch. 4).
/// E* and G* are the pair's effective moduli (pair_params.hpp). Elastic energy stored at xi:
/// (8/15) E* sqrt(R*) xi^(5/2).

#include "dem/contact/contact_state.hpp"
#include "dem/contact/effective_moduli.hpp"
#include "dem/contact/restitution.hpp"
#include "dem/contact/time_step.hpp"

#include <cmath>
#include <string_view>

namespace pulvis::dem {

struct Hertz {
  static constexpr std::string_view name        = "hertz";
  static constexpr std::string_view description = "Hertz, k_t = 8 G* a (Mindlin)";
  /// Exponent of the force-overlap law, for the restitution-to-damping conversion.
  static constexpr ElasticExponent exponent = ElasticExponent::hertz;
  /// The Rayleigh time of the material bounds the time step (elastic waves in the sphere).
  static constexpr bool rayleigh_limited = true;

  template <class P>
  [[nodiscard]] static ElasticForce elastic(const P& p, double xi, double r_star) {
    const double a = std::sqrt(r_star * xi);
    return {4.0 / 3.0 * p.e_star * a * xi, 2 * p.e_star * a, 8 * p.g_star * a, a};
  }
  template <class P> [[nodiscard]] static double energy(const P& p, double xi, double r_star) {
    return 8.0 / 15.0 * p.e_star * std::sqrt(r_star) * xi * xi * std::sqrt(xi);
  }
  /// Damping ratio eta of F_d = eta sqrt(m* k) xi_dot that gives restitution e: with the tangent
  /// stiffness k = (3/2) F_el/xi, eta = eta_T / sqrt(3/2), eta_T of restitution.hpp.
  [[nodiscard]] static double restitution_damping_ratio(double e) {
    return damping_ratio_for(exponent, e) / std::sqrt(1.5);
  }
  /// Contact duration of an impact at `speed` (elastic), with the moduli scaled by `stiffening`.
  [[nodiscard]] static double contact_time(const Material& a, const Material& b, double m_star,
                                           double r_star, double speed, double stiffening) {
    return hertz_contact_time(m_star, r_star, stiffening * effective_youngs(a, b), speed);
  }
};

} // namespace pulvis::dem
