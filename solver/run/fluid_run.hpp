#pragma once
// The fluid's part of a run: steps the FluidDomain, stops the run on a
// failure (exit 3: a diverged step, a time step beyond the convective
// limit, a runaway speed), and collects what the outputs report of it: its
// timeseries.csv columns, its results frame (nodes and tetrahedra with
// their fields) and its summary.json block.

#include "solver/io/results_frame.hpp"
#include "solver/io/timeseries_writer.hpp"
#include "solver/pfem/fluid_domain.hpp"
#include "solver/scene/scene.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace millsim::run {

class FluidRun {
public:
  // `agitator`: the rotation of the domain's agitator (the mill's shaft and
  // discs), or null without one.
  FluidRun(pfem::FluidDomain& fluid, std::string model, const scene::PartRotation* agitator);

  // One fluid step of dt ending at step `step`, the agitator at its speed
  // at the step's end; throws SimulationError.
  void advance(long long step, double dt, const Eigen::Vector3d& gravity);
  // Of the last step: the torque the drive applies against the fluid about
  // the agitator's axis (N·m) and its power T·ω (W); 0 without an agitator.
  double drive_torque() const { return drive_torque_; }
  double drive_power() const { return drive_power_; }
  double kinetic_energy() const { return kinetic_energy_; }  // J, after the last step
  // The viscous dissipation ∫2μ·D:D dV of the current state (W): what the
  // mesh resolves, without the stabilisation's own.
  double viscous_power() const;
  // Throws SimulationError when a node is faster than max_speed (m/s).
  void check_speed(long long step, double time, double max_speed) const;

  static std::vector<io::Column> columns();
  std::vector<double> row() const;  // one value per column
  io::PointSet snapshot() const;
  void add_summary(nlohmann::ordered_json& summary) const;
  std::string setup_line(double dt) const;  // what was built, for the log
  // A line for the log when the run's fluid was faster than its fastest
  // wall by more than overshoot_warning (a fluid driven by its walls stays
  // near their speed: faster is the convection's dispersion on a mesh too
  // coarse for the flow); empty otherwise.
  std::string overshoot_line() const;
  static constexpr double overshoot_warning = 1.2;

private:
  pfem::FluidDomain& fluid_;
  std::string model_;
  const scene::PartRotation* agitator_;
  std::size_t initial_nodes_;
  double initial_volume_;
  std::array<double, 6> initial_extent_;
  double largest_volume_change_ = 0;  // relative to the initial volume
  double kinetic_energy_ = 0;         // J, after the last step
  double max_speed_ = 0;              // m/s, after the last step
  double limit_ = 0;                  // s, the convective limit for the next step (0: none yet)
  double drive_torque_ = 0, drive_power_ = 0;
  double largest_speed_ratio_ = 0;  // of the fluid's fastest node to the fastest wall node, over the steps at full speed (none: 0)
  double remesh_s_ = 0, assemble_s_ = 0, factorise_s_ = 0, solve_s_ = 0, wall_load_s_ = 0;
  double volume_correction_ = 0;  // m³, added by the volume correction so far
};

}  // namespace millsim::run
