#include "progress_meter.hpp"

#include <cmath>
#include <cstdio>

namespace millsim::run {

namespace {
std::string clock_text(double seconds)
{
  if (!std::isfinite(seconds) || seconds < 0) return "--:--:--";
  const long long s = std::llround(seconds);
  char text[32];
  std::snprintf(text, sizeof text, "%02lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
  return text;
}
}  // namespace

ProgressMeter::ProgressMeter(std::ostream& out, bool enabled, bool terminal, double end_time, long long total_steps, double plain_interval)
    : out_(out),
      enabled_(enabled),
      terminal_(terminal),
      end_time_(end_time),
      total_steps_(total_steps),
      interval_(terminal ? 0.2 : plain_interval),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_)
{
}

void ProgressMeter::update(double time, long long step)
{
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_print_).count() < interval_) return;
  last_print_ = now;
  print(time, step, false);
}

void ProgressMeter::finish(double time, long long step)
{
  if (enabled_) print(time, step, true);
}

void ProgressMeter::print(double time, long long step, bool final)
{
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? step / elapsed : 0;
  const double eta = rate > 0 ? (total_steps_ - step) / rate : NAN;
  const double percent = total_steps_ > 0 ? 100.0 * step / total_steps_ : 100.0;
  char line[200];
  std::snprintf(line, sizeof line, "t = %.6g / %.6g s  %5.1f%%  step %lld/%lld  %.3g steps/s  %s %s", time, end_time_, percent, step,
                total_steps_, rate, final ? "elapsed" : "ETA", clock_text(final ? elapsed : eta).c_str());
  if (terminal_)
    out_ << "\r\033[K" << line << (final ? "\n" : "") << std::flush;
  else
    out_ << line << "\n" << std::flush;
}

}  // namespace millsim::run
