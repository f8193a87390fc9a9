#pragma once
/// @file conduction.hpp
/// @brief Conduction through a contact (Batchelor & O'Brien, Proc. R. Soc. A 355, 313 (1977)):
///   H = 4 k_eff a,  k_eff = k_i k_j / (k_i + k_j)  (particle-particle),
///   H = 4 a k_p k_w / (k_p + k_w)                    (particle-wall, the wall a half-space k_w),
/// the same formula with the wall's material as partner. Softened particles have too large a
/// contact: H uses the radius the real modulus would give, a_real = a_sim (E*_real/E*_sim)^(-x),
/// x = 1/3 for quasi-static (Hertz) contacts, 1/5 for impact-dominated ones (a_max ~ E*^(-1/5)).
/// A pair's `conduction` coefficient holds 4 k_eff (a_real/a_sim), so H = conduction * a.
/// A wall whose conductivity varies from point to point (a substrate of several materials)
/// replaces its material's k_m by the local k_w: local_wall_factor.

#include "dem/contact/effective_moduli.hpp"

#include <cmath>

namespace pulvis::dem {

/// Exponent x of the contact-radius correction for softened particles
/// (heat.contact_radius_exponent).
struct ConductionOptions {
  double radius_exponent = 1.0 / 3.0;
};

/// The pair's conduction coefficient 4 k_eff (a_real/a_sim) [W/(m K)]; 0 unless both conduct.
[[nodiscard]] inline double conduction_coefficient(const Material& a, const Material& b,
                                                   double e_star, const ConductionOptions& heat) {
  if (!(a.thermal_conductivity > 0 && b.thermal_conductivity > 0))
    return 0;
  // a_real/a_sim = (E*_real/E*_sim)^(-x), E*_real from the real moduli where given.
  Material ra = a, rb = b;
  if (a.real_youngs_modulus > 0)
    ra.youngs_modulus = a.real_youngs_modulus;
  if (b.real_youngs_modulus > 0)
    rb.youngs_modulus = b.real_youngs_modulus;
  const double factor = std::pow(effective_youngs(ra, rb) / e_star, -heat.radius_exponent);
  return 4 * a.thermal_conductivity * b.thermal_conductivity /
         (a.thermal_conductivity + b.thermal_conductivity) * factor;
}

/// Conductance of a contact of radius a [W/K].
[[nodiscard]] inline double contact_conductance(double conduction, double a) {
  return conduction * a;
}

/// Factor on a particle-wall conductance computed with the wall material's k_m when the wall's
/// local conductivity at the contact is k_w: (k_w/(k_p + k_w)) / (k_m/(k_p + k_m)).
[[nodiscard]] inline double local_wall_factor(double k_p, double k_m, double k_w) {
  return (k_w / (k_p + k_w)) / (k_m / (k_p + k_m));
}

} // namespace pulvis::dem
