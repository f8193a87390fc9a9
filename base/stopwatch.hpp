#pragma once
/// @file stopwatch.hpp
/// @brief Adds the wall time of a scope to a running total (where a run's time goes).

#include <chrono>

namespace pulvis {

class Stopwatch {
public:
  explicit Stopwatch(double& total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~Stopwatch() {
    total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  Stopwatch(const Stopwatch&)            = delete;
  Stopwatch& operator=(const Stopwatch&) = delete;

private:
  double&                               total_;
  std::chrono::steady_clock::time_point start_;
};

} // namespace pulvis
