#pragma once
// Drive torque and power of the turning parts, sampled every step: means over
// each output interval (for timeseries.csv) and the mean and standard
// deviation over the steady window (for summary.json).

#include <cstddef>

namespace millsim::run {

class PowerMeter {
public:
  explicit PowerMeter(double window_start) : window_start_(window_start) {}

  // One step at time t: the drive torque (N·m, summed over the parts) and
  // power (W).
  void add(double t, double torque, double power);

  // Means since the previous call (0 when no step was added), then restart.
  struct Interval {
    double torque, power;
  };
  Interval take_interval();

  std::size_t window_samples() const { return window_count_; }
  double window_power_mean() const { return power_mean_; }
  double window_power_std() const;  // population standard deviation of the per-step power
  double window_torque_mean() const { return torque_mean_; }

private:
  double window_start_;
  double interval_torque_ = 0, interval_power_ = 0;
  std::size_t interval_count_ = 0;
  std::size_t window_count_ = 0;
  double power_mean_ = 0, power_m2_ = 0, torque_mean_ = 0;  // Welford
};

}  // namespace millsim::run
