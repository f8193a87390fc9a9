#pragma once
/// @file reorder.hpp
/// @brief Reordering per-particle arrays: new index k holds old index order[k].

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

namespace pulvis::dem {

/// a[k] <- a[order[k]] for k < order.size(); entries not named by `order` are dropped. An empty
/// array (an optional field not in use) stays empty.
/// The copy goes through a buffer kept per element type and thread, which then holds the
/// array's old storage for the next call: reordering at every neighbour-list build then neither
/// allocates nor zeroes memory, and the arrays keep the capacity their ghosts need (a fresh
/// vector of exactly n elements would be reallocated as ghosts are appended, page faults and
/// all: 14 % of a blade run's time before this).
template <class T> void apply_order(std::vector<T>& a, const std::vector<std::uint32_t>& order) {
  if (a.empty())
    return;
  thread_local std::vector<T> out;
  out.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    out[k] = a[order[k]];
  a.swap(out);
}

/// The order (for apply_order) that sorts the first n entries of `key` ascending, e.g. particles
/// or bodies by id.
inline std::vector<std::uint32_t> ascending_order(const std::vector<std::uint32_t>& key,
                                                  std::size_t                       n) {
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), std::uint32_t(0));
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  return order;
}

/// Keeps the entries whose flag in `remove` is 0, in order. An empty array stays empty.
template <class T> void apply_keep(std::vector<T>& a, const std::vector<char>& remove) {
  if (a.empty())
    return;
  std::size_t w = 0;
  for (std::size_t i = 0; i < remove.size(); ++i)
    if (!remove[i])
      a[w++] = a[i];
  a.resize(w);
}

} // namespace pulvis::dem
