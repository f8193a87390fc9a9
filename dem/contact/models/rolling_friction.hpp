#pragma once
/// @file rolling_friction.hpp
/// @brief What the rolling resistance models share: the rolling friction coefficient mu_r of each
/// material (`rolling_friction`), mixed as the arithmetic mean, and its report. A rolling model
/// that uses mu_r derives from RollingFriction.

#include "dem/contact/material_key.hpp"

namespace pulvis::dem {

struct RollingFriction {
  struct Params {
    double mu_roll = 0; ///< rolling friction [-]
  };
  static constexpr MaterialKey material_keys[] = {
      {"rolling_friction", Range::non_negative(), "mu_r [-] (default 0)",
       [](Material& m) -> double& { return m.rolling_friction; }}};

  template <class Law, class P> static void mix(const Material& a, const Material& b, P& p) {
    p.mu_roll = 0.5 * (a.rolling_friction + b.rolling_friction);
  }
  template <class P> static void report(const P& p, double, double, PairReport& out) {
    out.push_back({"rolling_friction", "mu_r", p.mu_roll});
  }
};

} // namespace pulvis::dem
