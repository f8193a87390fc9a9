#pragma once
/// @file pair_stash.hpp
/// @brief Entries keyed by a pair of particle ids (pair_key), collected in any order and then
/// looked up by key: how the neighbour list carries contact history across a rebuild.
///
/// index() groups the entries by the pair's lower id with a counting sort when the ids are dense
/// (the largest id below 8 entries per id plus 65536), so that find() scans the few entries of
/// one particle; with sparse ids (MPI halos of a large run) it sorts them by key and find()
/// searches. Either way a build costs O(k) or O(k log k) for k entries, and a lookup O(1) or
/// O(log k), instead of a sort and a binary search per listed pair.

#include <algorithm>
#include <cstdint>
#include <vector>

namespace pulvis::dem {

/// S has a member `std::uint64_t key` (pair_key: lower id in the high 32 bits).
template <class S> class PairStash {
public:
  void clear() {
    items_.clear();
    max_low_ = 0;
    dense_   = false;
  }
  void add(const S& s) {
    items_.push_back(s);
    max_low_ = std::max(max_low_, std::uint32_t(s.key >> 32));
  }
  [[nodiscard]] bool empty() const { return items_.empty(); }

  /// Call once after the last add() and before find().
  void index() {
    dense_ = !items_.empty() && std::size_t(max_low_) < 8 * items_.size() + 65536;
    if (!dense_) {
      std::sort(items_.begin(), items_.end(), [](const S& a, const S& b) { return a.key < b.key; });
      return;
    }
    // end_[a] = one past the entries of lower id a (the start of a's range is end_[a - 1]).
    end_.assign(std::size_t(max_low_) + 1, 0);
    for (const S& s : items_)
      ++end_[s.key >> 32];
    std::uint32_t sum = 0;
    for (auto& e : end_) {
      const std::uint32_t c = e;
      e                     = sum;
      sum += c;
    }
    sorted_.resize(items_.size());
    for (const S& s : items_)
      sorted_[end_[s.key >> 32]++] = s;
    items_.swap(sorted_);
  }

  /// The entry of `key`, or nullptr.
  [[nodiscard]] const S* find(std::uint64_t key) const {
    if (dense_) {
      const auto low = std::uint32_t(key >> 32);
      if (low > max_low_)
        return nullptr;
      for (std::uint32_t k = low == 0 ? 0 : end_[low - 1]; k < end_[low]; ++k)
        if (items_[k].key == key)
          return &items_[k];
      return nullptr;
    }
    auto it = std::lower_bound(items_.begin(), items_.end(), key,
                               [](const S& s, std::uint64_t v) { return s.key < v; });
    return it != items_.end() && it->key == key ? &*it : nullptr;
  }

  /// Calls f(entry) for every entry whose lower id is `low` (after index()).
  template <class F> void for_lower_id(std::uint32_t low, F&& f) const {
    if (dense_) {
      if (low > max_low_)
        return;
      for (std::uint32_t k = low == 0 ? 0 : end_[low - 1]; k < end_[low]; ++k)
        f(items_[k]);
      return;
    }
    auto it = std::lower_bound(items_.begin(), items_.end(), std::uint64_t(low) << 32,
                               [](const S& s, std::uint64_t v) { return s.key < v; });
    for (; it != items_.end() && (it->key >> 32) == low; ++it)
      f(*it);
  }

  [[nodiscard]] std::size_t bytes() const {
    return (items_.capacity() + sorted_.capacity()) * sizeof(S) +
           end_.capacity() * sizeof(std::uint32_t);
  }

private:
  std::vector<S>             items_, sorted_;
  std::vector<std::uint32_t> end_;
  std::uint32_t              max_low_ = 0;
  bool                       dense_   = false;
};

} // namespace pulvis::dem
