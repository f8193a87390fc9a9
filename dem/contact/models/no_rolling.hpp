#pragma once
/// @file no_rolling.hpp
/// @brief Rolling role: no rolling resistance (relative rolling is resisted only through the
/// tangential force's lever arm).

#include "dem/contact/contact_state.hpp"

#include <string_view>

namespace pulvis::dem {

struct NoRolling {
  static constexpr std::string_view name        = "none";
  static constexpr std::string_view description = "no rolling resistance";
  /// The model adds no torque (the law skips it at compile time).
  static constexpr bool active  = false;
  static constexpr bool history = false;

  template <class P>
  [[nodiscard]] static Vec3 torque(const P&, const ContactState&, const NormalForce&, Vec3&,
                                   double) {
    return {};
  }
};

} // namespace pulvis::dem
