#pragma once
/// @file no_twisting.hpp
/// @brief Twisting role: spin about the contact normal is not resisted.

#include "dem/contact/contact_state.hpp"

#include <string_view>

namespace pulvis::dem {

struct NoTwisting {
  static constexpr std::string_view name        = "none";
  static constexpr std::string_view description = "no twisting resistance";
  /// Adds no torque: the law skips the role at compile time (no cost).
  static constexpr bool active = false;
};

} // namespace pulvis::dem
