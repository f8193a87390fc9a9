#include "coupling/acceleration.hpp"

#include <algorithm>
#include <cmath>

namespace pulvis::coupling {

void Acceleration::initialize() {
  omega_ = cap_;
  if (relaxation_ == Relaxation::aitken && last_ != 0)
    omega_ = std::copysign(std::min(cap_, std::abs(last_)), last_);
  r_old_.clear();
}

void Acceleration::perform(std::vector<double>& x, const std::vector<double>& r) {
  if (!r_old_.empty() && relaxation_ == Relaxation::aitken) {
    double num = 0, den = 0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double d = r[i] - r_old_[i];
      num += r_old_[i] * d;
      den += d * d;
    }
    if (den > 0)
      omega_ = -omega_ * num / den;
  }
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] += omega_ * r[i];
  r_old_ = r;
}

} // namespace pulvis::coupling
