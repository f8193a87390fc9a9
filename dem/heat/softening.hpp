#pragma once
/// @file softening.hpp
/// @brief E*(T) softening of one contact, the same for particle pairs and walls: the pair's
/// parameters scaled by the floored factor of HeatSettings::stiffness_factor (dem/heat/heat.hpp) at
/// the contact's mean temperature, (T_i + T_j)/2 or (T_i + T_wall)/2.

#include "dem/contact/pair_params.hpp"
#include "dem/heat/heat.hpp"

namespace pulvis::dem {

struct ContactSoftening {
  bool   floored    = false; ///< E*(T) hit its floor at some contact
  double floored_at = 0;     ///< the first such contact temperature [K]

  /// p with E*(t_mean) applied.
  void apply(const HeatSettings& s, PairParams& p, double t_mean) {
    bool         hit = false;
    const double f   = s.stiffness_factor(t_mean, hit);
    if (hit && !floored) {
      floored    = true;
      floored_at = t_mean;
    }
    soften(p, f);
  }
};

} // namespace pulvis::dem
