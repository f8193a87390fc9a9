/// @file overlap_core.cpp
/// @brief The core of the scene's settings (overlap_core.hpp).
#include "dem/contact/overlap_core.hpp"

#include "dem/contact/restitution.hpp"

namespace pulvis::dem {

OverlapCore make_overlap_core(const OverlapCoreSettings& s, double max_overlap_fraction,
                              double restitution) {
  OverlapCore core;
  if (!s.enabled)
    return core;
  core.onset = s.onset * max_overlap_fraction;
  core.w_dt  = 2 * std::numbers::pi / s.steps_per_period;
  core.eta   = restitution < 1 ? damping_ratio_for(ElasticExponent::linear, restitution) : 0.0;
  return core;
}

} // namespace pulvis::dem
