#include "fluid_run.hpp"

#include "solver/errors.hpp"
#include "solver/pfem/cholmod_library.hpp"
#include "solver/scene/scene_schema.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

namespace millsim::run {

namespace {

// x_min, x_max, y_min, y_max, z_min, z_max of the nodes in the fluid.
std::array<double, 6> fluid_extent(const pfem::FluidDomain& fluid)
{
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::array<double, 6> e{inf, -inf, inf, -inf, inf, -inf};
  const auto& x = fluid.nodes().position;
  for (std::size_t a = 0; a < x.size(); ++a) {
    if (!fluid.mesh().in_fluid[a]) continue;
    for (int k = 0; k < 3; ++k) {
      e[2 * k] = std::min(e[2 * k], x[a][k]);
      e[2 * k + 1] = std::max(e[2 * k + 1], x[a][k]);
    }
  }
  return e;
}

}  // namespace

FluidRun::FluidRun(pfem::FluidDomain& fluid, std::string model, const scene::PartRotation* agitator)
    : fluid_(fluid),
      model_(std::move(model)),
      agitator_(agitator),
      initial_nodes_(fluid.nodes().size()),
      initial_volume_(fluid.volume()),
      initial_extent_(fluid_extent(fluid))
{
  // The pressure solve falls back to CHOLMOD (loaded on first use, not
  // linked) wherever its iterations stall: loaded here, so that a machine
  // without it says so before the first step, not at some step of the run.
  pfem::cholmod_library();
}

void FluidRun::advance(long long step, double dt, const Eigen::Vector3d& gravity)
{
  const double t = step * dt;
  const double omega = agitator_ ? agitator_->angular_velocity(t) : 0.0;
  if (agitator_) fluid_.set_agitator_speed(omega);
  pfem::FluidDomainReport report;
  try {
    report = fluid_.advance(dt, gravity);
  } catch (const pfem::FluidDivergence& diverged) {
    throw SimulationError(
        step, t, "fluid node " + std::to_string(diverged.node()),
        "non-finite fluid velocity or pressure: the fluid step diverged (time step too large for the mesh, or the mesh "
        "tangled)");
  }
  if (agitator_) {
    const auto start = std::chrono::steady_clock::now();
    drive_torque_ = -fluid_.agitator_torque(gravity);  // the drive holds the agitator against the fluid's torque
    drive_power_ = drive_torque_ * omega;
    wall_load_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  remesh_s_ += report.remesh_s;
  assemble_s_ += report.step.assemble_s;
  factorise_s_ += report.step.factorise_s;
  solve_s_ += report.step.solve_s;
  kinetic_energy_ = report.kinetic_energy;
  volume_correction_ += report.volume_correction;
  max_speed_ = report.step.max_speed;
  // Counted at full speed only: early in the ramp the walls barely move and
  // the inlet's plug alone would make the ratio large.
  if (agitator_ && t >= agitator_->start_time + agitator_->ramp_time) {
    double wall = 0;
    const pfem::FluidNodes& nodes = fluid_.nodes();
    for (std::size_t a = 0; a < nodes.size(); ++a)
      if (nodes.wall[a]) wall = std::max(wall, nodes.wall_velocity[a].norm());
    if (wall > 0) largest_speed_ratio_ = std::max(largest_speed_ratio_, max_speed_ / wall);
  }
  limit_ = report.step.convective_limit_s;
  largest_volume_change_ = std::max(largest_volume_change_, std::abs(report.volume / initial_volume_ - 1));
  // The next step would move a node across its tetrahedron's shortest
  // edge: the mesh tangles and what follows is not a solution.
  if (limit_ > 0 && dt > limit_)
    throw SimulationError(step, t, "fluid",
                          "the time step " + scene::format_value(dt) + " s exceeds the fluid's convective limit " +
                              scene::format_value(limit_) +
                              " s (shortest edge over speed: a node would cross its element in one step) at a speed of " +
                              scene::format_value(max_speed_) + " m/s; lower simulation.time_step or fluid.courant");
}

void FluidRun::check_speed(long long step, double time, double max_speed) const
{
  const auto& u = fluid_.nodes().velocity;
  for (std::size_t a = 0; a < u.size(); ++a)
    if (!(u[a].norm() <= max_speed))
      throw SimulationError(step, time, "fluid node " + std::to_string(a),
                            std::isfinite(u[a].norm()) ? "runaway fluid speed: faster than simulation.max_speed = " +
                                                             scene::format_value(max_speed) + " m/s; the fluid step is unstable"
                                                       : "non-finite fluid velocity: the state is lost");
}

std::vector<io::Column> FluidRun::columns()
{
  return {{"fluid_nodes", "-"},          {"fluid_volume", "m³"},        {"fluid_volume_change", "-"},
          {"fluid_kinetic_energy", "J"}, {"fluid_max_speed", "m/s"},    {"fluid_x_min", "m"},
          {"fluid_x_max", "m"},          {"fluid_y_min", "m"},          {"fluid_y_max", "m"},
          {"fluid_z_min", "m"},          {"fluid_z_max", "m"},          {"fluid_remeshes", "-"},
          {"fluid_step_limit", "s"},     {"fluid_remesh_time", "s"},    {"fluid_assemble_time", "s"},
          {"fluid_solve_time", "s"},     {"fluid_inflow_rate", "m³/s"}, {"fluid_outflow_rate", "m³/s"},
          {"fluid_dissipation", "W"}};
}

std::vector<double> FluidRun::row() const
{
  const double volume = fluid_.volume();
  const std::array<double, 6> e = fluid_extent(fluid_);
  return {static_cast<double>(fluid_.nodes().size()),
          volume,
          volume / initial_volume_ - 1,
          kinetic_energy_,
          max_speed_,
          e[0],
          e[1],
          e[2],
          e[3],
          e[4],
          e[5],
          static_cast<double>(fluid_.remeshes()),
          limit_,
          remesh_s_,
          assemble_s_,
          factorise_s_ + solve_s_,
          fluid_.inflow_rate(),
          fluid_.outflow_rate(),
          viscous_power()};
}

double FluidRun::viscous_power() const { return pfem::viscous_dissipation(fluid_.nodes(), fluid_.mesh(), fluid_.fluid()); }

io::PointSet FluidRun::snapshot() const
{
  const pfem::FluidNodes& nodes = fluid_.nodes();
  io::PointSet set;
  set.name = "fluid";
  std::vector<double> velocity;
  for (std::size_t a = 0; a < nodes.size(); ++a) {
    set.positions.insert(set.positions.end(), {nodes.position[a].x(), nodes.position[a].y(), nodes.position[a].z()});
    velocity.insert(velocity.end(), {nodes.velocity[a].x(), nodes.velocity[a].y(), nodes.velocity[a].z()});
  }
  set.point_fields.push_back({"velocity", "m/s", 3, std::move(velocity), {}, {}});
  // Before the first step the pressure is not computed yet (the first step
  // starts from the body forces' balance): no field rather than zeros.
  if (nodes.pressure.size() == nodes.size()) set.point_fields.push_back({"pressure", "Pa", 1, nodes.pressure, {}, {}});
  std::vector<std::int32_t> boundary(nodes.size(), 0);  // 0 inside, 1 held (no slip), 2 free slip
  for (std::size_t a = 0; a < nodes.size(); ++a)
    boundary[a] = nodes.wall[a] ? 1 : (!nodes.slip_normal.empty() && nodes.slip_normal[a].squaredNorm() > 0 ? 2 : 0);
  set.point_fields.push_back({"wall", "-", 1, {}, std::move(boundary), {}});
  for (const auto& t : fluid_.mesh().tetrahedra) set.tetrahedra.insert(set.tetrahedra.end(), {t[0], t[1], t[2], t[3]});
  pfem::ElementRates rates = pfem::element_rates(nodes, fluid_.mesh(), fluid_.fluid());
  set.cell_fields.push_back({"shear_rate", "1/s", 1, std::move(rates.shear_rate), {}, {}});
  set.cell_fields.push_back({"viscosity", "Pa·s", 1, std::move(rates.viscosity), {}, {}});
  return set;
}

void FluidRun::add_summary(nlohmann::ordered_json& s) const
{
  const pfem::Fluid& f = fluid_.fluid();
  s["fluid"] = {
      {"model", model_},
      {"density_kg_m3", f.density},
      {"viscosity_Pa_s", f.viscosity},
      {"nodes_initial", initial_nodes_},
      {"nodes", fluid_.nodes().size()},
      {"merged_nodes", fluid_.removed_nodes()},
      {"added_nodes", fluid_.added_nodes()},
      {"remeshes", fluid_.remeshes()},
      {"volume_initial_m3", initial_volume_},
      {"volume_m3", fluid_.volume()},
      {"largest_volume_change", largest_volume_change_},
      {"volume_correction_m3", volume_correction_},
      {"initial_extent_m", initial_extent_},
      {"kinetic_energy_J", kinetic_energy_},
      {"largest_speed_over_wall_speed", largest_speed_ratio_},
      {"times_s",
       {{"remesh", remesh_s_}, {"assemble", assemble_s_}, {"factorise", factorise_s_}, {"solve", solve_s_}, {"wall_load", wall_load_s_}}}};
}

std::string FluidRun::setup_line(double dt) const
{
  char line[512];
  std::snprintf(line, sizeof line, "millsim: fluid (%s) of %zu nodes, %zu tetrahedra, %.6g m³; time step %.4g s\n",
                model_.c_str(), fluid_.nodes().size(), fluid_.mesh().tetrahedra.size(), initial_volume_, dt);
  return line;
}

std::string FluidRun::overshoot_line() const
{
  if (largest_speed_ratio_ <= overshoot_warning) return "";
  char line[512];
  std::snprintf(line, sizeof line,
                "millsim: warning: the fluid ran %.2f times as fast as its fastest wall: the mesh is too coarse for the flow "
                "(the convection's dispersion), and the power is the mesh's; refine fluid.node_spacing\n",
                largest_speed_ratio_);
  return line;
}

}  // namespace millsim::run
