#pragma once
/// @file error.hpp
/// @brief The two error tiers of Pulvis.
///
/// - PULVIS_CHECK(cond, fmt, args...) guards user input, I/O and numerical breakdown. It is
///   always on and throws pulvis::Error (or a subclass) with a formatted message.
/// - PULVIS_ASSERT(cond[, fmt, args...]) guards internal invariants; compiled out in Release
///   (kept by PULVIS_ASSERTS=ON); without a message it names the condition.
///
/// InputError marks bad user input (exit code 2); RunError marks a failure during a run (exit 1).

#include <fmt/format.h>
#include <stdexcept>
#include <string>
#include <utility>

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
namespace pulvis::detail {
/// What a failed PULVIS_ASSERT says: its message, or without one the condition's text.
inline std::string assert_what(const char* condition) {
  return condition;
}
template <class... A>
std::string assert_what(const char* /*condition*/, fmt::format_string<A...> what, A&&... args) {
  return fmt::format(what, std::forward<A>(args)...);
}
} // namespace pulvis::detail
#define PULVIS_ASSERT(cond, ...)                                                                   \
  do {                                                                                             \
    if (!(cond))                                                                                   \
      throw ::pulvis::Error(                                                                       \
          fmt::format("internal error at {}:{}: {}", __FILE__, __LINE__,                           \
                      ::pulvis::detail::assert_what(#cond __VA_OPT__(, ) __VA_ARGS__)));           \
  } while (false)
#endif
