#pragma once
/// @file acceleration.hpp
/// @brief The relaxation of the implicit scheme's fixed-point iteration, apart from the scheme
/// (as preCICE keeps its acceleration apart from its coupling schemes).
///
/// The implicit window iterates x_{k+1} = x_k + omega_k r_k, r_k = H(x_k) - x_k, on the lattice
/// of the substrate's top temperature at the window's end (plate_exchange.hpp). omega is either
/// a constant (coupling.relaxation_factor), or Aitken's dynamic factor (Irons & Tuck, IJNME 1,
/// 275 (1969); Kuettler & Wall, Comput. Mech. 43, 61 (2008)):
///
///   omega_k = -omega_{k-1} r_{k-1} . (r_k - r_{k-1}) / |r_k - r_{k-1}|^2,
///
/// started in each window from the last window's final factor, capped at the given one (its
/// sign kept): the window before is the best guess of the contraction of this one.

#include "coupling/coupling_options.hpp"

#include <vector>

namespace pulvis::coupling {

class Acceleration {
public:
  explicit Acceleration(const CouplingOptions& options)
      : relaxation_(options.relaxation), cap_(options.omega) {}

  /// At a window's start: the first iteration's factor.
  void initialize();
  /// One update of the iterate: x += omega r, omega first updated from the residuals (Aitken,
  /// from the window's second iteration on).
  void perform(std::vector<double>& x, const std::vector<double>& r);
  /// At the window's end (converged or not): keeps the factor for the next window.
  void finish() { last_ = omega_; }

  [[nodiscard]] double omega() const { return omega_; }
  /// The factor the next window starts from (0: none yet), for checkpoints.
  [[nodiscard]] double last_omega() const { return last_; }
  void                 set_last_omega(double omega) { last_ = omega; }

private:
  Relaxation          relaxation_;
  double              cap_;
  double              omega_ = 0;
  double              last_  = 0;
  std::vector<double> r_old_; // the residual of the iteration before (empty: first iteration)
};

} // namespace pulvis::coupling
