#include "coupling/macro_step.hpp"

#include <algorithm>

namespace pulvis::coupling {

MacroStep::MacroStep(const MacroStepChoice& choice, double dt, double tau)
    : automatic_(choice.automatic) {
  if (choice.automatic)
    steps_ =
        std::isfinite(tau) ? std::max(1L, long(std::floor(choice.fraction * tau / dt))) : 1000L;
  else
    steps_ = std::max(1L, std::lround(choice.seconds / dt));
  seconds_ = double(steps_) * dt;
}

} // namespace pulvis::coupling
