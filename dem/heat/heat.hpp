#pragma once
/// @file heat.hpp
/// @brief Particle heat transfer: the laws, as small pure functions, and the scene's heat settings.
///
/// Lumped temperature per particle (Biot number << 1): C_i dT_i/dt = sum_j Q_ij + Q_wall + Q_conv
/// + Q_rad, with C_i = m_i c_i.
/// - Conduction through a contact: Q_ij = H_ij (T_j - T_i), H of dem/contact/conduction.hpp
///   (Batchelor & O'Brien 1977, with the real modulus's contact radius for softened particles).
/// - Convection: Q = h A_s (T_gas - T_p), h given, or Ranz & Marshall (1952):
///   Nu = 2 + 0.6 Re^(1/2) Pr^(1/3), Re = rho_f d |u_f - v_p| / mu_f, Pr = c_f mu_f / k_f, h = Nu
///   k_f/d.
/// - Radiation to the background: Q = eps sigma A_s (T_bg^4 - T_p^4).
///   A_s is the particle's exposed surface (4 pi r^2 for a sphere).
/// - Temperature-dependent stiffness (Luding et al., J. Mech. Phys. Solids 53, 455 (2005)):
///   E*(T_ij) = E0*/alpha [1 + (alpha - 1) tanh((T_m - T_ij)/dT)], T_ij the contact's mean
///   temperature. For alpha > 2 this turns negative above T_m + dT artanh(1/(alpha - 1)): the
///   engine floors the factor at `minimum_fraction` (never a non-positive modulus) and warns once.

#include "base/vec3.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace pulvis::dem {

inline constexpr double kStefanBoltzmann = 5.670374419e-8; ///< sigma [W m^-2 K^-4]

/// Ranz-Marshall heat transfer coefficient [W/(m^2 K)].
[[nodiscard]] inline double ranz_marshall_h(double d, double k_f, double rho_f, double mu_f,
                                            double c_f, double rel_speed) {
  const double re = rho_f * d * rel_speed / mu_f, pr = c_f * mu_f / k_f;
  return (2 + 0.6 * std::sqrt(re) * std::cbrt(pr)) * k_f / d;
}
/// Net radiative power received [W].
[[nodiscard]] inline double radiation_power(double emissivity, double area, double t, double t_bg) {
  const double t2 = t * t, b2 = t_bg * t_bg;
  return emissivity * kStefanBoltzmann * area * (b2 * b2 - t2 * t2);
}

/// E*(T)/E0* of Luding et al., unfloored. tanh u is taken as 1 - 2/(1 + e^{2u}): one exp, a
/// third of the cost of the library's tanh (which goes through expm1; with it, 10 % of a heated
/// spreading run went into this function), to round-off in the factor (absolute error a few
/// 1e-16; e^{2u} overflowing to infinity gives exactly 1).
[[nodiscard]] inline double softening_factor(double t, double alpha, double t_melt, double width) {
  const double tanh_u = 1 - 2 / (1 + std::exp(2 * (t_melt - t) / width));
  return (1 + (alpha - 1) * tanh_u) / alpha;
}

/// Scene-level heat settings. A scene without a `heat` section has enabled == false and the
/// engine allocates and computes nothing thermal.
struct HeatSettings {
  bool enabled = false;
  // Gas around the particles.
  bool   convection       = false;
  double gas_temperature  = 293.15; ///< [K]
  double h                = 0;      ///< given coefficient [W/(m^2 K)]; 0 with ranz_marshall
  bool   ranz_marshall    = false;
  double gas_conductivity = 0, gas_density = 0, gas_viscosity = 0, gas_heat_capacity = 0;
  Vec3   gas_velocity;
  // Radiation.
  bool                radiation = false;
  std::vector<double> emissivity_by_material;          ///< indexed by material
  double              background_temperature = 293.15; ///< [K]
  // Contact radius correction exponent (1/3 quasi-static, 1/5 impacts).
  double radius_exponent = 1.0 / 3.0;
  // Temperature-dependent stiffness.
  bool   softening        = false;
  double alpha            = 2;
  double melt_temperature = 451;  ///< T_m [K]
  double melt_width       = 20;   ///< dT [K]
  double minimum_fraction = 0.01; ///< floor of E*(T)/E0*
  /// Largest E*(T)/E0* the scene can reach (>1 when alpha < 1: stiffening), for the time step.
  [[nodiscard]] double max_softening_factor() const {
    return softening ? std::max(1.0, (2 - alpha) / alpha) : 1.0;
  }
  /// E*(T)/E0*, floored; sets `floored` when the floor was applied.
  [[nodiscard]] double stiffness_factor(double t, bool& floored) const {
    const double f = softening_factor(t, alpha, melt_temperature, melt_width);
    if (f < minimum_fraction) {
      floored = true;
      return minimum_fraction;
    }
    return f;
  }
  /// Temperature above which the floor applies (infinity if never).
  [[nodiscard]] double floor_temperature() const {
    // Solve (1 + (alpha-1) tanh(u))/alpha = f_min for u = (T_m - T)/dT.
    const double th = (alpha * minimum_fraction - 1) / (alpha - 1);
    if (alpha == 1 || th <= -1 || th >= 1)
      return INFINITY;
    return melt_temperature - melt_width * std::atanh(th);
  }
};

} // namespace pulvis::dem
