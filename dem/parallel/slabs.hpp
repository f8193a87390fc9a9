#pragma once
/// @file slabs.hpp
/// @brief The particles' decomposition over MPI ranks: slabs along x, the spreading direction.
///
/// Rank r owns the particles with bound[r] <= x < bound[r + 1] (bound[0] = -inf, bound[P] = +inf).
/// The bounds are quantiles of the particles' x (balanced(): each rank about N / P particles),
/// moved as the powder moves with the blade (Halo::rebalance). Slabs along the spreading
/// direction: a layer is long and thin, so the interface between two slabs is a cross-section of
/// the heap, the smallest a cut can be; this is LIGGGHTS' and LAMMPS' `balance x` for one axis.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace pulvis::dem {

struct Slabs {
  std::vector<double> bound; ///< P + 1 entries, ascending

  /// The rank whose slab holds x.
  [[nodiscard]] int owner(double x) const {
    const auto it = std::upper_bound(bound.begin() + 1, bound.end() - 1, x);
    return int(it - (bound.begin() + 1));
  }
  /// Slab r clipped to [lo, hi] (a periodic axis: the box); empty when lo > hi of the result.
  [[nodiscard]] std::pair<double, double> clipped(int r, double lo, double hi) const {
    return {std::max(bound[r], lo), std::min(bound[r + 1], hi)};
  }
  /// Equal slabs of [lo, hi] (before any particle is known).
  [[nodiscard]] static Slabs uniform(int ranks, double lo, double hi) {
    Slabs s;
    s.bound.resize(std::size_t(ranks) + 1);
    for (int r = 0; r <= ranks; ++r)
      s.bound[r] = lo + (hi - lo) * r / ranks;
    s.bound.front() = -std::numeric_limits<double>::infinity();
    s.bound.back()  = std::numeric_limits<double>::infinity();
    return s;
  }
  /// Slabs with about equal counts from a histogram of x over [lo, hi] (counts[k]: particles in
  /// bin k, bins of equal width): each inner bound at the bin edge where the running count passes
  /// r N / P.
  [[nodiscard]] static Slabs balanced(int ranks, double lo, double hi,
                                      const std::vector<long long>& counts) {
    Slabs     s     = uniform(ranks, lo, hi);
    long long total = 0;
    for (auto c : counts)
      total += c;
    if (total == 0)
      return s;
    const double width = (hi - lo) / double(counts.size());
    long long    sum   = 0;
    std::size_t  k     = 0;
    for (int r = 1; r < ranks; ++r) {
      const long long want = (total * r + ranks / 2) / ranks;
      while (k < counts.size() && sum + counts[k] <= want)
        sum += counts[k++];
      s.bound[r] = std::max(s.bound[r - 1], lo + width * double(k));
    }
    return s;
  }
};

} // namespace pulvis::dem
