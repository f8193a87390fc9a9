#pragma once
/// @file coupling_options.hpp
/// @brief The `coupling` section of a scene: scheme, relaxation and macro step
/// (plate_exchange.hpp).

#include <cstddef>

namespace pulvis::coupling {

enum class CouplingScheme { explicit_staggered, implicit };
enum class Relaxation { constant, aitken };

struct CouplingOptions {
  CouplingScheme scheme             = CouplingScheme::explicit_staggered;
  Relaxation     relaxation         = Relaxation::aitken;
  double         omega              = 1.0;  ///< constant factor, or Aitken's first (and its cap)
  double         tolerance          = 1e-6; ///< [K], max-norm change of the plate lattice
  int            max_iterations     = 30;
  double         record_limit_bytes = 4e9; ///< thermal record of one implicit window
};

/// The Dirichlet-Neumann stability estimate of a scene's exchange (stability.hpp).
struct ExchangeStability {
  double               powder_admittance    = 0;  ///< Y_D [W/(m^2 K)]
  double               substrate_admittance = 0;  ///< Y_N [W/(m^2 K)]
  const char*          substrate_material   = ""; ///< the top material of least admittance
  double               contact_conductance  = 0;  ///< H [W/K]
  double               particle_capacity    = 0;  ///< C [J/K]
  double               contacts_per_area    = 0;  ///< n_c [1/m^2]
  double               substrate_time       = 0;  ///< h^2 / alpha, fastest top material [s]
  double               powder_time          = 0;  ///< C / H [s]
  [[nodiscard]] double factor() const { return powder_admittance / substrate_admittance; }
  [[nodiscard]] double reversed_factor() const { return substrate_admittance / powder_admittance; }
  [[nodiscard]] double optimal_relaxation() const { return 1 / (1 + factor()); }
};

[[nodiscard]] inline const char* to_string(CouplingScheme s) {
  return s == CouplingScheme::implicit ? "implicit" : "explicit";
}
[[nodiscard]] inline const char* to_string(Relaxation r) {
  return r == Relaxation::aitken ? "aitken" : "constant";
}

} // namespace pulvis::coupling
