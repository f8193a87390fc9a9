#pragma once
/// @file effective_moduli.hpp
/// @brief Effective moduli of two materials in contact (Johnson, Contact Mechanics, 1985):
///   1/E* = (1 - nu_1^2)/E_1 + (1 - nu_2^2)/E_2,
///   1/G* = 2(2 - nu_1)(1 + nu_1)/E_1 + 2(2 - nu_2)(1 + nu_2)/E_2.

#include "dem/contact/material.hpp"

namespace pulvis::dem {

[[nodiscard]] inline double effective_youngs(const Material& a, const Material& b) {
  return 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

[[nodiscard]] inline double effective_shear(const Material& a, const Material& b) {
  return 1.0 / (2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus +
                2 * (2 - b.poisson_ratio) * (1 + b.poisson_ratio) / b.youngs_modulus);
}

} // namespace pulvis::dem
