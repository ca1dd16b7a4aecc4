#include "power_meter.hpp"

#include <cmath>

namespace millsim::run {

void PowerMeter::add(double t, double dt, double torque, double power, double absorbed, double fluid_power)
{
  interval_torque_ += torque;
  interval_power_ += power;
  interval_fluid_power_ += fluid_power;
  ++interval_count_;
  // The window's first step only opens it (its energy is the start value).
  if (t - dt < window_start_) return;
  drive_work_ += power * dt;
  absorbed_work_ += absorbed;
  ++window_count_;
  const double n = static_cast<double>(window_count_);
  const double delta = power - power_mean_;
  power_mean_ += delta / n;
  power_m2_ += delta * (power - power_mean_);
  torque_mean_ += (torque - torque_mean_) / n;
  fluid_power_mean_ += (fluid_power - fluid_power_mean_) / n;
}

PowerMeter::Interval PowerMeter::take_interval()
{
  const double n = static_cast<double>(interval_count_);
  const Interval mean =
      interval_count_ ? Interval{interval_torque_ / n, interval_power_ / n, interval_fluid_power_ / n} : Interval{0, 0, 0};
  interval_torque_ = interval_power_ = interval_fluid_power_ = 0;
  interval_count_ = 0;
  return mean;
}

double PowerMeter::window_power_std() const { return window_count_ ? std::sqrt(power_m2_ / static_cast<double>(window_count_)) : 0.0; }

}  // namespace millsim::run
