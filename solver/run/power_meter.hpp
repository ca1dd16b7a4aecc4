#pragma once
// Drive torque and power of the turning parts, sampled every step: means over
// each output interval (for timeseries.csv), the mean and standard deviation
// over the steady window (for summary.json), and the window's energy
// balance: the drive's work against the work absorbed by the contacts (or
// the fluid's viscous dissipation) plus the change of the media's (or the
// fluid's) kinetic and potential energy.

#include <cmath>
#include <cstddef>

namespace millsim::run {

class PowerMeter {
public:
  explicit PowerMeter(double window_start) : window_start_(window_start) {}

  // One step of length dt ending at time t: the drive torque (N·m, summed
  // over the turning parts), its power (W), the work absorbed in the step
  // (J: by the contacts, or in a mill without media by the fluid's resolved
  // viscous dissipation) and the part of the power that went into the fluid (W).
  void add(double t, double dt, double torque, double power, double absorbed, double fluid_power);
  // Absorbed work (J) of a step already added inside the window, known only
  // after it.
  void add_absorbed(double absorbed) { absorbed_work_ += absorbed; }

  // The media's energy (kinetic + rotational + potential, J) when the window
  // opens and when it closes.
  bool window_open(double t) const { return t >= window_start_; }
  void set_energy_at_start(double e) { energy_start_ = e; }
  struct Balance {
    double drive_work, absorbed_work, energy_change;
    double relative_error() const { return drive_work != 0 ? (absorbed_work + energy_change - drive_work) / drive_work : 0.0; }
    // The share of the drive work that neither the absorbed work nor the
    // energy change account for (a fluid's: what its stabilisation dissipated).
    double unresolved_ratio() const { return -relative_error(); }
    // The media's energy change over the drive work. A window's mean power
    // stands for the steady state only when this is small: otherwise part of
    // the drive work went into spinning up the bed (or the bed's settling
    // paid for part of the dissipation).
    double energy_change_ratio() const { return drive_work != 0 ? energy_change / drive_work : 0.0; }
    static constexpr double steady_ratio = 0.05;  // |ratio| at most this: "steady"
    bool steady() const { return std::abs(energy_change_ratio()) <= steady_ratio; }
  };
  Balance balance(double energy_at_end) const { return {drive_work_, absorbed_work_, energy_at_end - energy_start_}; }

  // Means since the previous call (0 when no step was added), then restart.
  struct Interval {
    double torque, power, fluid_power;
  };
  Interval take_interval();

  std::size_t window_samples() const { return window_count_; }
  double window_power_mean() const { return power_mean_; }
  double window_power_std() const;  // population standard deviation of the per-step power
  double window_torque_mean() const { return torque_mean_; }
  double window_fluid_power_mean() const { return fluid_power_mean_; }

private:
  double window_start_;
  double interval_torque_ = 0, interval_power_ = 0, interval_fluid_power_ = 0;
  std::size_t interval_count_ = 0;
  std::size_t window_count_ = 0;
  double power_mean_ = 0, power_m2_ = 0, torque_mean_ = 0, fluid_power_mean_ = 0;  // Welford
  double drive_work_ = 0, absorbed_work_ = 0, energy_start_ = 0;
};

}  // namespace millsim::run
