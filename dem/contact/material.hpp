#pragma once
/// @file material.hpp
/// @brief Material properties (the mixed parameters of a pair: dem/contact/pair_params.hpp).

#include <functional>
#include <map>
#include <string>
#include <string_view>

namespace pulvis::dem {

/// How the normal contact dissipates energy, per material.
struct DampingSpec {
  /// Target coefficient of normal restitution in (0, 1]; < 0 when `constant_a` is given instead.
  double restitution = -1;
  /// Impact speed [m/s] and particle diameter [m] at which `restitution` holds (viscoelastic
  /// Hertz only: its restitution depends on speed and size, so the target names a reference).
  double reference_speed    = 0.1;
  double reference_diameter = 0;
  /// Viscoelastic damping constant A [s] of Brilliantov et al. (1996), given directly.
  double constant_a = -1;
};

struct Material {
  std::string name;
  double      density                    = 0;   ///< [kg/m^3]
  double      youngs_modulus             = 0;   ///< E [Pa]
  double      poisson_ratio              = 0.3; ///< nu [-]
  double      friction                   = 0.5; ///< sliding friction coefficient mu [-]
  double      rolling_friction           = 0.0; ///< rolling resistance coefficient mu_r [-]
  double      normal_stiffness           = 0;   ///< k_n [N/m], linear spring-dashpot model only
  double      tangential_stiffness_ratio = 2.0 / 7.0; ///< k_t/k_n, linear model only
  DampingSpec damping;
  // Thermal properties (used when the scene has heat).
  double heat_capacity        = 0; ///< specific heat c [J/(kg K)]
  double thermal_conductivity = 0; ///< k [W/(m K)]
  double emissivity           = 0; ///< [-], for radiation
  double real_youngs_modulus  = 0; ///< [Pa]; > 0: contact radii for conduction use it
  /// Properties of contact models that have no field above (MaterialKey::field == nullptr), by
  /// YAML key; only those the scene gave.
  std::map<std::string, double, std::less<>> properties;

  /// properties[key], or `fallback` when the scene did not give it.
  [[nodiscard]] double property(std::string_view key, double fallback) const {
    const auto it = properties.find(key);
    return it == properties.end() ? fallback : it->second;
  }
};

} // namespace pulvis::dem
