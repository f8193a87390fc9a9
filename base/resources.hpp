#pragma once
/// @file resources.hpp
/// @brief What a run may ask of the machine before `pulvis check` refuses it up front.
///
/// A scene whose memory estimate exceeds the machine's memory, or whose step count no machine
/// finishes, is bad input: refused with the numbers, before anything is built or allocated,
/// instead of ending in std::bad_alloc or running for ever.

#include <unistd.h>

namespace pulvis {

/// Physical memory of this machine in bytes (0 if unknown).
[[nodiscard]] inline double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? double(pages) * double(page) : 0.0;
}

/// The share of the physical memory a run may plan to use.
inline constexpr double kMemoryShare = 0.8;

/// The most time steps a scene may ask for: 1e10 steps are days even for a handful of particles
/// at 1e5 steps per second; beyond that a step or an end time is a typo (1e-300, 1e300).
inline constexpr double kMaxSteps = 1e10;

} // namespace pulvis
