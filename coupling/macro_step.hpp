#pragma once
/// @file macro_step.hpp
/// @brief The macro step: the window between two exchanges of the powder and the substrate, a
/// whole number of DEM steps (docs/coupling.md, "The macro step").
///
/// Automatic, it is a fraction of the shorter of the two time scales the exchange must resolve,
/// the substrate's h^2/alpha at its top mesh size and the powder's C/H at the plate
/// (stability.hpp): tau = min(tau_s, tau_p), n = max(1, floor(fraction tau / dt)). Given, it is
/// the nearest whole number of DEM steps to the request. Either way the window's length in
/// seconds is n dt, and a window ends after every n-th DEM step; both the run loop and the
/// exchange read them here.

#include <cmath>

namespace pulvis::coupling {

/// What the scene asks for (`coupling.macro_step`, `coupling.macro_step_fraction`).
struct MacroStepChoice {
  bool   automatic = true; ///< from the time scales
  double fraction  = 0.1;  ///< of the shorter time scale, when automatic
  double seconds   = 0;    ///< [s] the requested length, when given
};

class MacroStep {
public:
  /// One DEM step of dt (a scene without a substrate exchanges nothing).
  MacroStep() = default;
  /// The choice resolved at the DEM step dt, with the shorter time scale tau [s] (automatic
  /// only; infinite: no contact conducts, 1000 DEM steps).
  MacroStep(const MacroStepChoice& choice, double dt, double tau);

  [[nodiscard]] long   dem_steps() const { return steps_; }
  [[nodiscard]] double seconds() const { return seconds_; }
  [[nodiscard]] bool   automatic() const { return automatic_; }

  /// True if the window ends after the run's `steps_run`-th DEM step.
  [[nodiscard]] bool ends_window(long steps_run) const { return steps_run % steps_ == 0; }

  /// The length to advance the substrate by for a window planned `planned` seconds long that ran
  /// `elapsed`: the planned length unless the window was cut short. t0 + n dt - t0 differs from
  /// n dt by rounding, and a length that changes by rounding would make the substrate rebuild its
  /// matrix.
  [[nodiscard]] static double window_length(double planned, double elapsed) {
    return std::abs(elapsed - planned) <= 1e-9 * planned ? planned : elapsed;
  }

private:
  long   steps_     = 1;
  double seconds_   = 0;
  bool   automatic_ = false;
};

} // namespace pulvis::coupling
