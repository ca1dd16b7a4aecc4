#pragma once
// Progress of a run on stderr: simulated time, percentage, steps/s and ETA.
// On a terminal one line is redrawn a few times a second; otherwise (a log
// file, CI) a plain line is printed every `plain_interval` seconds.

#include <chrono>
#include <ostream>

namespace millsim::run {

class ProgressMeter {
public:
  ProgressMeter(std::ostream& out, bool enabled, bool terminal, double end_time, long long total_steps, double plain_interval);
  void update(double time, long long step);
  void finish(double time, long long step);

private:
  void print(double time, long long step, bool final);

  std::ostream& out_;
  bool enabled_, terminal_;
  double end_time_;
  long long total_steps_;
  double interval_;
  std::chrono::steady_clock::time_point start_, last_print_;
};

}  // namespace millsim::run
