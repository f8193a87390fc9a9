#pragma once
/// @file rolling_friction.hpp
/// @brief The parameter the rolling resistance models share: the rolling friction coefficient
/// mu_r of each material (`rolling_friction`), mixed as the arithmetic mean.

#include "dem/contact/material_key.hpp"

namespace pulvis::dem {

struct RollingFrictionParams {
  double mu_roll = 0; ///< rolling friction [-]
};

inline constexpr MaterialKey kRollingFrictionKey = {
    "rolling_friction", Range::non_negative(), "mu_r [-] (default 0)",
    [](Material& m) -> double& { return m.rolling_friction; }};

template <class P> void mix_rolling_friction(const Material& a, const Material& b, P& p) {
  p.mu_roll = 0.5 * (a.rolling_friction + b.rolling_friction);
}

} // namespace pulvis::dem
