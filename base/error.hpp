#pragma once
/// @file error.hpp
/// @brief The two error tiers of Pulvis.
///
/// - PULVIS_CHECK(cond, fmt, args...) guards user input, I/O and numerical breakdown. It is
///   always on and throws pulvis::Error (or a subclass) with a formatted message.
/// - PULVIS_ASSERT(cond, fmt, args...) guards internal invariants; compiled out in Release.
///
/// InputError marks bad user input (exit code 2); RunError marks a failure during a run (exit 1).

#include <fmt/format.h>
#include <stdexcept>
#include <string>

namespace pulvis {

class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Bad input: the scene or the command line is wrong. `pulvis` exits with code 2.
class InputError : public Error {
public:
  using Error::Error;
};

/// A failure during a run (instability, solver divergence). `pulvis` exits with code 1.
class RunError : public Error {
public:
  using Error::Error;
};

} // namespace pulvis

#define PULVIS_CHECK(cond, ...)                                                                    \
  do {                                                                                             \
    if (!(cond))                                                                                   \
      throw ::pulvis::Error(fmt::format(__VA_ARGS__));                                             \
  } while (false)

#define PULVIS_INPUT_CHECK(cond, ...)                                                              \
  do {                                                                                             \
    if (!(cond))                                                                                   \
      throw ::pulvis::InputError(fmt::format(__VA_ARGS__));                                        \
  } while (false)

#ifdef NDEBUG
#define PULVIS_ASSERT(cond, ...) ((void)0)
#else
#define PULVIS_ASSERT(cond, ...)                                                                   \
  do {                                                                                             \
    if (!(cond))                                                                                   \
      throw ::pulvis::Error(fmt::format("internal error at {}:{}: {}", __FILE__, __LINE__,         \
                                        fmt::format(__VA_ARGS__)));                                \
  } while (false)
#endif
