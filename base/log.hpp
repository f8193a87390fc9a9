#pragma once
/// @file log.hpp
/// @brief One logger for the whole program, and the progress line of a long run.

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace pulvis {

enum class LogLevel { quiet = 0, info = 1, debug = 2 };

/// Global verbosity (set once by the program).
void     set_log_level(LogLevel level);
LogLevel log_level();

void log_line(const std::string& text);  ///< to stderr, always
void warn_line(const std::string& text); ///< "warning: ..." to stderr

template <class... Args> void log_info(fmt::format_string<Args...> f, Args&&... args) {
  if (log_level() >= LogLevel::info)
    log_line(fmt::format(f, std::forward<Args>(args)...));
}
template <class... Args> void log_warn(fmt::format_string<Args...> f, Args&&... args) {
  warn_line(fmt::format(f, std::forward<Args>(args)...));
}

/// Progress of a run: on a terminal one self-overwriting line (simulated time, steps/s, ETA),
/// otherwise a plain log line every `interval` seconds of wall time.
class Progress {
public:
  explicit Progress(double t_end, double interval_s = 10.0);
  /// Reports the state; cheap to call every step (checks the clock rarely).
  void update(double t, long step, const std::string& extra = {});
  /// Ends the progress line.
  void finish(double t, long step);
  /// When the run is now expected to end (a run that stops once static ends well before its
  /// t_end): the percentage and the ETA count towards it, shown as "of ~T s".
  void expect_end(double t) { expected_ = t; }

private:
  void print(double t, long step, const std::string& extra, bool final);

  using Clock = std::chrono::steady_clock;
  double            t_end_;
  double            expected_ = 0; // 0: t_end_
  double            interval_;
  bool              tty_;
  Clock::time_point start_, last_;
  long              last_step_ = 0;
  long              calls_     = 0;
  // The state at the first update: a restarted run's rate and ETA count from there.
  bool   begun_ = false;
  double t0_    = 0;
};

} // namespace pulvis
