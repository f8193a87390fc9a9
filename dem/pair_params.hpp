#pragma once
/// @file pair_params.hpp
/// @brief Parameters of a pair of materials, mixed once per scene.
///
/// Mixing rules (Johnson, Contact Mechanics, 1985):
///   1/E* = (1 - nu_1^2)/E_1 + (1 - nu_2^2)/E_2,
///   1/G* = 2(2 - nu_1)(1 + nu_1)/E_1 + 2(2 - nu_2)(1 + nu_2)/E_2,
/// friction and rolling friction as arithmetic means, the linear stiffness in series. The
/// restitution target of a pair is the mean of the two materials' targets; the viscoelastic A of a
/// pair is derived from it (see pair_a in pair_params.cpp).

#include "dem/material.hpp"

#include <cstdint>
#include <vector>

namespace pulvis::dem {

/// Which normal law a scene uses (the rest of the law is fixed by the choice).
enum class NormalLaw { hertz_viscoelastic, hertz_restitution, linear };
/// Which rolling resistance a scene uses.
enum class RollingLaw { none, constant_torque, elastic_plastic };

struct PairParams {
  double e_star  = 0; ///< effective Young's modulus E* [Pa]
  double g_star  = 0; ///< effective shear modulus G* [Pa]
  double mu      = 0; ///< sliding friction [-]
  double mu_roll = 0; ///< rolling friction [-]
  double a_visc  = 0; ///< viscoelastic damping constant A [s] (hertz_viscoelastic)
  double eta     = 0; ///< damping ratio: F_d = eta sqrt(m* k) xi_dot (hertz_restitution, linear)
  double k_n     = 0; ///< normal stiffness [N/m] (linear)
  double k_t     = 0; ///< tangential stiffness [N/m] (linear)
  double restitution = 1; ///< target restitution, for reports
  /// Conduction: H = conduction * a, conduction = 4 k_eff (a_real/a_sim) [W/(m K)].
  double conduction = 0;
};

/// Exponent of the contact-radius correction for softened particles (heat.hpp); set before
/// building a PairTable for a scene with heat.
struct ConductionOptions {
  double radius_exponent = 1.0 / 3.0;
};

/// Mixes the parameters of two materials for the chosen law.
[[nodiscard]] PairParams mix(const Material& a, const Material& b, NormalLaw law,
                             const ConductionOptions& heat = {});

/// Table of mixed parameters for every pair of materials, indexed [i * n + j].
class PairTable {
public:
  PairTable() = default;
  PairTable(const std::vector<Material>& materials, NormalLaw law,
            const ConductionOptions& heat = {});
  [[nodiscard]] const PairParams& operator()(std::size_t i, std::size_t j) const {
    return table_[i * n_ + j];
  }
  [[nodiscard]] std::size_t n() const { return n_; }

private:
  std::size_t             n_ = 0;
  std::vector<PairParams> table_;
};

/// Effective modulus of two materials.
[[nodiscard]] double effective_youngs(const Material& a, const Material& b);
[[nodiscard]] double effective_shear(const Material& a, const Material& b);

} // namespace pulvis::dem
