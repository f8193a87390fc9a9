#include "base/log.hpp"

#include <algorithm>

#include <unistd.h>

namespace pulvis {

namespace {
LogLevel g_level = LogLevel::info;

std::string human_seconds(double s) {
  if (!std::isfinite(s) || s < 0)
    return "?";
  if (s < 120)
    return fmt::format("{:.0f}s", s);
  if (s < 7200)
    return fmt::format("{:.0f}m{:02.0f}s", std::floor(s / 60), std::fmod(s, 60.0));
  return fmt::format("{:.0f}h{:02.0f}m", std::floor(s / 3600), std::fmod(s / 60, 60.0));
}
} // namespace

void set_log_level(LogLevel level) {
  g_level = level;
}
LogLevel log_level() {
  return g_level;
}

void log_line(const std::string& text) {
  std::fputs(text.c_str(), stderr);
  std::fputc('\n', stderr);
}
void warn_line(const std::string& text) {
  log_line("warning: " + text);
}

Progress::Progress(double t_end, double interval_s)
    : t_end_(t_end), interval_(interval_s), tty_(isatty(fileno(stderr)) != 0), start_(Clock::now()),
      last_(start_) {
  if (tty_)
    interval_ = 0.5;
}

void Progress::update(double t, long step, const std::string& extra) {
  if (log_level() < LogLevel::info)
    return;
  if (!begun_) {
    begun_     = true;
    t0_        = t;
    last_step_ = step;
  }
  if (++calls_ % 64 != 0)
    return;
  const auto now = Clock::now();
  if (std::chrono::duration<double>(now - last_).count() < interval_)
    return;
  print(t, step, extra, false);
}

void Progress::finish(double t, long step) {
  if (log_level() < LogLevel::info)
    return;
  print(t, step, {}, true);
}

void Progress::print(double t, long step, const std::string& extra, bool final) {
  const auto   now     = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double window  = std::chrono::duration<double>(now - last_).count();
  const double rate    = window > 0 ? double(step - last_step_) / window : 0.0;
  const bool   guess   = expected_ > 0 && expected_ < t_end_;
  const double end     = guess ? std::max(expected_, t) : t_end_;
  const double eta     = t > t0_ ? elapsed * (end - t) / (t - t0_) : -1.0;
  last_                = now;
  last_step_           = step;
  // Past the expected end the run goes on until it is static (at most t_end): no ETA to give.
  const bool        overdue = guess && t >= expected_ && !final;
  const std::string where =
      overdue ? fmt::format("past ~{:.3g} s, until static (t_end {:.3g} s)", expected_, t_end_)
              : fmt::format("of {}{:.3g} s ({:5.1f} %)", guess ? "~" : "", end,
                            end > 0 ? 100.0 * t / end : 100.0);
  const std::string line = fmt::format("t = {:.4e} s {}  step {}  {:.3g} steps/s  elapsed {}{}{}{}",
                                       t, where, step, rate, human_seconds(elapsed),
                                       final || overdue ? "" : "  ETA " + human_seconds(eta),
                                       extra.empty() ? "" : "  ", extra);
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s%s", line.c_str(), final ? "\n" : "");
    std::fflush(stderr);
  } else {
    log_line(line);
  }
}

} // namespace pulvis
