#include "simulation.hpp"

#include "fluid_run.hpp"
#include "interruption.hpp"
#include "kernels/motion_integration.hpp"
#include "kernels/state_diagnostics.hpp"
#include "phase_timers.hpp"
#include "power_meter.hpp"
#include "progress_meter.hpp"
#include "solver/build_info.hpp"
#include "solver/coupling/particle_transfer.hpp"
#include "solver/dem/dem_model.hpp"
#include "solver/errors.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/io/results_writer.hpp"
#include "solver/io/spectrum_output.hpp"
#include "solver/io/timeseries_writer.hpp"
#include "world.hpp"

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <regex>
#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace millsim::run {

namespace fs = std::filesystem;

namespace {

// Removes the files in `folder` whose names match `names` (listed first,
// removed after: no removal while the folder is read).
void remove_matching(const fs::path& folder, const std::regex& names)
{
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(folder))
    if (std::regex_match(entry.path().filename().string(), names)) stale.push_back(entry.path());
  for (const auto& file : stale) fs::remove(file);
}

// Removes what an earlier run left in the directory (only millsim's own
// files), so no stale frame can be mistaken for this run's: its outputs, and
// the temporaries of a write it was killed in (io::temporary_path_for names
// them ".NAME.tmp.PID").
void prepare_directory(const fs::path& directory)
{
  fs::create_directories(directory);
  // Each output, or the temporary of one.
  static const std::regex outputs(R"(\.?(summary\.json|timeseries\.csv|spectrum\.csv|results\.h5|results\.xdmf|scene\.toml)(\.tmp\.[0-9]+)?)");
  remove_matching(directory, outputs);
  // The frames: frame_NNNNNN.h5 and their temporaries; files of the user's
  // own in frames/ stay, and so does the folder then.
  const fs::path frames = directory / "frames";
  static const std::regex frame_files(R"(\.?frame_[0-9]+\.h5(\.tmp\.[0-9]+)?)");
  if (fs::is_directory(frames)) {
    remove_matching(frames, frame_files);
    if (fs::is_empty(frames)) fs::remove(frames);
  }
}

std::string utc_now()
{
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return text;
}

// A mesh as written to a frame, turned by `angle` about the part's axis.
io::MeshSnapshot mesh_snapshot(const geometry::TriangleMesh& mesh, const scene::PartRotation& rotation = {}, double angle = 0)
{
  io::MeshSnapshot snapshot;
  snapshot.name = mesh.name;
  const Eigen::Vector3d point(rotation.axis_point[0], rotation.axis_point[1], rotation.axis_point[2]);
  const Eigen::Vector3d axis(rotation.axis[0], rotation.axis[1], rotation.axis[2]);
  const double c = std::cos(angle), s = std::sin(angle);
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d d = v - point;
    const Eigen::Vector3d x = point + c * d + s * axis.cross(d) + (1 - c) * axis.dot(d) * axis;  // Rodrigues
    snapshot.vertices.insert(snapshot.vertices.end(), {x.x(), x.y(), x.z()});
  }
  for (const auto& t : mesh.triangles) snapshot.triangles.insert(snapshot.triangles.end(), {t[0], t[1], t[2]});
  return snapshot;
}

const std::vector<io::Column> timeseries_columns = {
    {"time", "s"},
    {"step", "-"},
    {"kinetic_energy", "J"},
    {"rotational_energy", "J"},
    {"potential_energy", "J"},
    {"total_energy", "J"},
    {"momentum_x", "kg·m/s"},
    {"momentum_y", "kg·m/s"},
    {"momentum_z", "kg·m/s"},
    {"max_speed", "m/s"},
    {"contacts", "-"},
    {"coordination_number", "-"},
    {"wall_contacts", "-"},
    {"max_overlap_ratio", "-"},
    {"neighbor_rebuilds", "-"},
    {"drive_torque", "N·m"},  // mean over the steps since the previous row
    {"power", "W"},           // likewise
};

class Run {
public:
  Run(const scene::Scene& scene, const RunOptions& options, std::ostream& log)
      : scene_(scene),
        options_(options),
        log_(log),
        dt_(scene.time_step),
        total_steps_(scene.step_count()),
        steps_per_output_(scene.steps_per_output()),
        started_(std::chrono::steady_clock::now()),
        started_at_(utc_now())
  {
  }

  RunResult execute()
  {
    {
      auto timer = timers_.measure("setup");
      // The world first: insertion can still find the scene unusable (exit 2)
      // before anything is written.
      world_ = build_world(scene_);
#ifdef __GLIBC__
      // The insertion's host arrays are freed by now, but glibc keeps their
      // pages where they fall between live blocks (its mmap threshold grows
      // after the first large free), and the run's own arrays then come from
      // fresh pages: handing them back here lowers the peak of 1e6 beads
      // from 320 to 273 MB (docs/performance.md, Memory).
      malloc_trim(0);
#endif
      if (scene_.particles) {
        dem_.emplace(scene_, world_.particles, world_.meshes);
        power_.emplace(scene_.power_window_start);
        dem_->update_contact_search(world_.particles, 0, 0.0);
        dem_->compute_forces(world_.particles, dt_, 0, 0.0);
        // A window open from the start balances against the energy at t = 0
        // (advance() records it when the window opens during the run).
        if (power_->window_open(0.0)) power_->set_energy_at_start(media_energy());
        report_insertion();
      }
      if (world_.fluid) {
        // The mill's agitator drives the fluid that fills its chamber.
        const scene::PartRotation* agitator = scene_.fluid->fills_mill ? &scene_.mill->agitator : nullptr;
        fluid_.emplace(*world_.fluid, scene_.fluid->cross ? "cross" : "newtonian", agitator);
        if (options_.show_progress) log_ << fluid_->setup_line(dt_);
        if (!power_ && !world_.meshes.parts.empty()) {
          power_.emplace(scene_.power_window_start);
          if (power_->window_open(0.0)) power_->set_energy_at_start(media_energy());
        }
      }
      refuse_initial_speeds();
      prepare_directory(options_.output_directory);
      io::write_text_atomically(options_.output_directory / "scene.toml", scene::resolved_scene_toml(scene_.resolved, millsim_version()));
      results_.emplace(options_.output_directory, millsim_version());
      timeseries_.emplace(options_.output_directory / "timeseries.csv", columns());
    }
    ProgressMeter progress(log_, options_.show_progress, options_.progress_on_terminal, scene_.end_time, total_steps_,
                           scene_.progress_interval);
    const InterruptionGuard interruption;
    try {
      write_output(0);
      for (long long step = 1; step <= total_steps_; ++step) {
        const bool output = step % steps_per_output_ == 0 || step == total_steps_;
        const bool check = output || step % scene_.check_interval == 0;
        advance(step, check);
        if (check) check_state(step);
        if (output) write_output(step);
        progress.update(step * dt_, step);
        const int signal = step < total_steps_ ? InterruptionGuard::requested() : 0;  // at the last step: completed anyway
        if (signal) {
          // The state the user stopped at, with its full-step velocities
          // (advance may have deferred their closing half kick), checked like
          // every output.
          if (!check) {
            synchronise_velocities();
            check_state(step);
          }
          if (!output) write_output(step);
          progress.finish(step * dt_, step);
          interrupted_by_ = signal;
          write_summary("interrupted", nullptr);
          return {step, step * dt_, wall_time(), signal};
        }
      }
    } catch (const SimulationError& failure) {
      progress.finish(failure.time(), failure.step());
      write_summary("failed", &failure);
      throw;
    }
    progress.finish(total_steps_ * dt_, total_steps_);
    write_summary("completed", nullptr);
    if (options_.show_progress) timers_.print_table(log_, wall_time());
    if (fluid_) log_ << fluid_->overshoot_line();
    if (power_ && !world_.meshes.parts.empty()) {
      const PowerMeter::Balance b = power_->balance(media_energy());
      if (!b.steady())
        log_ << "millsim: warning: the power window [" << scene_.power_window_start << ", " << scene_.end_time
             << "] s is not steady: the energy of the mill's contents (" << (dem_ ? "media" : "fluid")
             << ") changed by " << 100 * b.energy_change_ratio()
             << "% of the drive work (more than " << 100 * PowerMeter::Balance::steady_ratio
             << (dem_ ? "%); settle longer (mill.start_time) or start the window later (power.window_start)\n"
                      : "%); run longer (simulation.end_time) or start the window later (power.window_start)\n");
      // A resolved flow turns the drive's work into viscous dissipation and
      // kinetic energy (the laminar test: within 0.3%); what is neither, the
      // stabilisation dissipated, and the power depends on the mesh by about
      // that much: beyond a tenth the run says so.
      constexpr double unresolved_warning = 0.1;
      if (!dem_ && b.drive_work > 0 && b.unresolved_ratio() > unresolved_warning)
        log_ << "millsim: warning: over the power window the viscous dissipation the mesh resolves and the fluid's kinetic energy "
                "account for "
             << 100 * (1 - b.unresolved_ratio())
             << "% of the drive work; the rest is dissipated by the convection's stabilisation on a mesh too coarse for the flow, "
                "so the power depends on the mesh by about that much (refine fluid.node_spacing; docs/mill-fluid.md)\n";
    }
    return {total_steps_, total_steps_ * dt_, wall_time()};
  }

private:
  // Without particles (a fluid-only run) the particles' columns are left out.
  bool fluid_only() const { return fluid_ && !scene_.particles; }

  // The drive's torque and power (timeseries_columns has them with the
  // particles), and the fluid's share of the power when the mill drives it.
  std::vector<io::Column> columns() const
  {
    std::vector<io::Column> list = fluid_only() ? std::vector<io::Column>{{"time", "s"}, {"step", "-"}} : timeseries_columns;
    if (fluid_only() && power_) list.insert(list.end(), {{"drive_torque", "N·m"}, {"power", "W"}});
    if (fluid_ && power_) list.push_back({"fluid_power", "W"});
    if (fluid_)
      for (auto& c : FluidRun::columns()) list.push_back(c);
    return list;
  }

  void report_insertion()
  {
    if (!options_.show_progress) return;
    const auto& r = world_.insertion;
    char line[1024];
    if (r.saved_time)
      std::snprintf(line, sizeof line, "millsim: started from %zu saved particles, %.6g kg (frame at t = %.6g s of %s); time step %.4g s\n",
                    r.count, r.mass, *r.saved_time, scene_.particles->restart_from->c_str(), dt_);
    else
      std::snprintf(line, sizeof line, "millsim: inserted %zu particles, %.6g kg, packing fraction %.4f of the region (%zu lattice sites); time step %.4g s\n",
                    r.count, r.mass, r.packing_fraction, r.lattice_sites, dt_);
    log_ << line;
  }

  // Completes a closing half kick that advance deferred (the full-step
  // velocities, for whatever reads them: an output, a check, the power window).
  void synchronise_velocities()
  {
    if (!half_kick_deferred_) return;
    auto timer = timers_.measure("integrate");
    Real correction = 0;
    half_kick(world_.particles, scene_.gravity, dt_, correction_pending_ ? &correction : nullptr);
    if (correction_pending_) take_power_correction(correction);
    half_kick_deferred_ = false;
  }

  // The contacts' work of the last step at the full-step velocities: its
  // half-step correction (half_step_power_correction) taken off, once the
  // kick that applies that step's forces has summed it.
  void take_power_correction(Real correction)
  {
    power_->add_absorbed(-0.5 * dt_ * dt_ * correction);
    correction_pending_ = false;
  }

  // Velocity Verlet: kick, drift, forces at the new positions, kick. Gravity
  // is applied in the kicks; contact forces come from the DEM. The fluid
  // steps after the particles (a fluid-only run has no particle work).
  // The closing half kick is deferred into the next step's opening one
  // (kick_and_drift) unless something reads the full-step velocities after
  // this step: `synchronise` (output, checks) or the power window's start.
  void advance(long long step, bool synchronise)
  {
    // The drive's torque and power over the turning parts, the contacts'
    // and the fluid's, and the work the contacts absorbed.
    double torque = 0, power = 0, absorbed = 0;
    if (!fluid_only()) {
      auto timer = timers_.measure("integrate");
      Real correction = 0;
      kick_and_drift(world_.particles, scene_.gravity, dt_, half_kick_deferred_, correction_pending_ ? &correction : nullptr);
      if (correction_pending_) take_power_correction(correction);
      half_kick_deferred_ = false;
    }
    if (dem_) {
      const auto& block = *scene_.particles;
      if (block.initial_size_ratio < 1 && (step - 1) * dt_ < block.growth_time)
        dem_->grow(world_.particles, block.size_ratio(step * dt_) / block.size_ratio((step - 1) * dt_));
      {
        auto timer = timers_.measure("contact search");
        dem_->update_contact_search(world_.particles, step, step * dt_);
      }
      {
        auto timer = timers_.measure("contact forces");
        dem_->compute_particle_forces(world_.particles, dt_);
      }
      // Mesh contacts (and the drive's power) timed apart when there are any.
      auto timer = timers_.measure(world_.meshes.parts.empty() ? "contact forces" : "mesh contacts");
      dem_->compute_mesh_forces(world_.particles, dt_, step * dt_);
      dem_->check_overlaps(world_.particles, step, step * dt_);
      if (!world_.meshes.parts.empty()) {
        // The torque on the agitator, not on the casing (which the media turn
        // the other way).
        const std::vector<double> torques = dem_->drive_torques();
        for (std::size_t p = 0; p < torques.size(); ++p)
          if (world_.meshes.parts[p].rotation.turns()) torque += torques[p];
        power += dem_->drive_power();
        // Work into the contacts, to be brought to the full-step velocities
        // inside the window by the next kick of these forces (take_power_correction).
        absorbed = dem_->absorbed_work();
        correction_pending_ = power_->window_open((step - 1) * dt_);
      }
    } else if (!fluid_only()) {
      clear_forces(world_.particles);
    }
    if (fluid_) {
      auto timer = timers_.measure("fluid");
      const Eigen::Vector3d g(scene_.gravity[0], scene_.gravity[1], scene_.gravity[2]);
      fluid_->advance(step, dt_, g);
      torque += fluid_->drive_torque();
      power += fluid_->drive_power();
      // Without media the window's balance is the fluid's: the drive's work
      // against the viscous dissipation the mesh resolves plus the change of
      // kinetic energy (one pass over the elements a step, in the window only).
      if (!dem_ && power_ && power_->window_open((step - 1) * dt_)) absorbed = fluid_->viscous_power() * dt_;
    }
    if (power_ && !world_.meshes.parts.empty())
      power_->add(step * dt_, dt_, torque, power, absorbed, fluid_ ? fluid_->drive_power() : 0.0);
    const bool window_opens = power_ && power_->window_open(step * dt_) && !power_->window_open((step - 1) * dt_);
    if (!fluid_only()) {
      half_kick_deferred_ = true;
      if (synchronise || window_opens || fluid_) synchronise_velocities();
    }
    if (window_opens) {
      auto timer = timers_.measure("diagnostics");
      power_->set_energy_at_start(media_energy());
    }
  }

  // The energy of the mill's contents: the media's kinetic and potential
  // energy, and the fluid's kinetic energy (its potential energy is the
  // same while the chamber runs full).
  double media_energy() const
  {
    const ParticleTotals e = particle_totals(world_.particles, scene_.gravity);
    return e.translational_kinetic_energy + e.rotational_kinetic_energy + e.potential_energy + (fluid_ ? fluid_->kinetic_energy() : 0.0);
  }

  // The state at t = 0 is input (particles.velocity_spread, a saved bed,
  // fluid.initial_velocity): a speed that the checks of every step would stop
  // is refused before anything is written, not reported as step 0 failing.
  void refuse_initial_speeds() const
  {
    const std::string expected = "expected above every speed at t = 0, and ";
    const int fast = first_particle_faster_than(world_.particles, scene_.max_speed);
    if (fast >= 0)
      throw InputError(scene_.resolved.issue("simulation.max_speed", expected + "particle " +
                                                                         std::to_string(coupling::particle_id_at(world_.particles, fast)) +
                                                                         " starts faster (particles.velocity_spread or the saved bed)"));
    if (!fluid_) return;
    try {
      fluid_->check_speed(0, 0.0, scene_.max_speed);
    } catch (const SimulationError& e) {
      throw InputError(scene_.resolved.issue("simulation.max_speed", expected + e.entity() + " starts faster (fluid.initial_velocity)"));
    }
  }

  void check_state(long long step)
  {
    auto timer = timers_.measure("failure checks");
    const int bad = first_non_finite_particle(world_.particles);
    if (bad >= 0)
      throw SimulationError(step, step * dt_, "particle " + std::to_string(coupling::particle_id_at(world_.particles, bad)),
                            "non-finite position or velocity (NaN or infinity): the state is lost");
    const int fast = first_particle_faster_than(world_.particles, scene_.max_speed);
    if (fast >= 0)
      throw SimulationError(step, step * dt_, "particle " + std::to_string(coupling::particle_id_at(world_.particles, fast)),
                            "runaway kinetic energy: faster than simulation.max_speed = " + scene::format_value(scene_.max_speed) +
                                " m/s; the integration is unstable (time step too large for the contact stiffness?)");
    if (fluid_) fluid_->check_speed(step, step * dt_, scene_.max_speed);
  }

  void write_output(long long step)
  {
    const double t = step * dt_;
    ParticleTotals totals;
    {
      auto timer = timers_.measure("diagnostics");
      totals = particle_totals(world_.particles, scene_.gravity);
    }
    auto timer = timers_.measure("output");
    io::ResultsFrame frame;
    frame.time = t;
    frame.step = step;
    if (!fluid_only()) frame.point_sets.push_back(coupling::particle_snapshot(world_.particles));
    if (fluid_) frame.point_sets.push_back(fluid_->snapshot());
    for (const auto& wall : world_.walls) frame.meshes.push_back(mesh_snapshot(wall));
    add_mesh_parts(frame, t);
    ContactSummary pairs, walls;
    long long rebuilds = 0;
    if (dem_) {
      pairs = dem_->last_particle_contacts();
      walls = dem_->last_wall_contacts();
      walls.wall_contacts = dem_->last_wall_contact_count();
      rebuilds = dem_->rebuild_count();
      const io::SpectrumTable spectrum =
          io::spectrum_table(scene_.spectrum.lowest_energy, scene_.spectrum.bins_per_decade, dem_->collision_counts(), t);
      io::write_spectrum_csv(options_.output_directory / "spectrum.csv", spectrum);
      results_->set_index_group("spectrum", io::spectrum_fields(spectrum));
      total_collisions_ = 0;
      for (double c : spectrum.collisions) total_collisions_ += static_cast<long long>(c);
    }
    results_->write(frame);
    const PowerMeter::Interval interval = power_ ? power_->take_interval() : PowerMeter::Interval{0, 0, 0};
    const double total = totals.translational_kinetic_energy + totals.rotational_kinetic_energy + totals.potential_energy;
    const double n = static_cast<double>(std::max<std::size_t>(1, world_.particles.size()));
    const double contacts = static_cast<double>(pairs.touching_pairs);
    std::vector<double> row{t, static_cast<double>(step)};
    if (!fluid_only())
      row.insert(row.end(), {totals.translational_kinetic_energy, totals.rotational_kinetic_energy, totals.potential_energy, total,
                             totals.momentum[0], totals.momentum[1], totals.momentum[2], totals.max_speed, contacts, 2 * contacts / n,
                             static_cast<double>(walls.wall_contacts), std::max(pairs.max_overlap_ratio, walls.max_overlap_ratio),
                             static_cast<double>(rebuilds), interval.torque, interval.power});
    if (fluid_only() && power_) row.insert(row.end(), {interval.torque, interval.power});
    if (fluid_ && power_) row.push_back(interval.fluid_power);
    if (fluid_)
      for (double v : fluid_->row()) row.push_back(v);
    timeseries_->add_row(row);
    last_output_step_ = step;
    write_summary("running", nullptr);
  }

  // The mesh parts at their angles at time t, with their wear depth (with media).
  void add_mesh_parts(io::ResultsFrame& frame, double t) const
  {
    if (world_.meshes.parts.empty()) return;
    const std::vector<double> wear = dem_ ? dem_->wear_depth() : std::vector<double>();
    std::size_t first = 0;
    for (const auto& part : world_.meshes.parts) {
      io::MeshSnapshot snapshot = mesh_snapshot(part.mesh, part.rotation, part.rotation.angle(t));
      const std::size_t n = part.mesh.triangles.size();
      if (dem_)
        snapshot.cell_fields.push_back({"wear_depth", "m", 1, std::vector<double>(wear.begin() + first, wear.begin() + first + n), {}, {}});
      if (!part.mesh.patch.empty()) snapshot.cell_fields.push_back({"patch", "-", 1, {}, part.mesh.patch, {}});
      first += n;
      frame.meshes.push_back(std::move(snapshot));
    }
  }

  // Power statistics and wear per part, for summary.json.
  void add_mill_summary(nlohmann::ordered_json& s, const std::string& status) const
  {
    if (world_.meshes.parts.empty() || !power_) return;
    s["power_window_s"] = {scene_.power_window_start, scene_.end_time};
    s["power_samples"] = power_->window_samples();
    s["power_W_mean"] = power_->window_power_mean();
    s["power_W_std"] = power_->window_power_std();
    s["torque_Nm_mean"] = power_->window_torque_mean();
    if (fluid_) {
      s["power_fluid_W_mean"] = power_->window_fluid_power_mean();
      s["power_contact_W_mean"] = power_->window_power_mean() - power_->window_fluid_power_mean();
    }
    if (status == "completed" && !dem_) {
      // Whether the window is steady (the fluid has stopped spinning up),
      // and how much of the drive's work the resolved viscous dissipation
      // and the kinetic energy do not account for: the stabilisation's.
      const PowerMeter::Balance b = power_->balance(media_energy());
      s["fluid_spin_up"] = {{"drive_work_J", b.drive_work},
                            {"kinetic_energy_change_J", b.energy_change},
                            {"kinetic_energy_change_ratio", b.energy_change_ratio()},
                            {"window_steady", b.steady()},
                            {"viscous_dissipation_J", b.absorbed_work},
                            {"unresolved_ratio", b.unresolved_ratio()}};
    }
    if (!dem_) return;
    if (status == "completed") {
      // Drive work = work absorbed by the contacts (dissipated, plus the
      // change of the energy stored in the springs) + change of the media's
      // kinetic and potential energy.
      const PowerMeter::Balance b = power_->balance(media_energy());
      s["energy_balance"] = {{"drive_work_J", b.drive_work},
                             {"contact_work_J", b.absorbed_work},
                             {"media_energy_change_J", b.energy_change},
                             {"relative_error", b.relative_error()},
                             {"media_energy_change_ratio", b.energy_change_ratio()},
                             {"window_steady", b.steady()}};
    }
    const std::vector<double> wear = dem_->wear_depth();
    nlohmann::ordered_json parts = nlohmann::ordered_json::object();
    std::size_t t = 0;
    for (const auto& part : world_.meshes.parts) {
      double volume = 0, deepest = 0;
      for (const auto& tri : part.mesh.triangles) {
        const auto& v = part.mesh.vertices;
        volume += wear[t] * 0.5 * (v[tri[1]] - v[tri[0]]).cross(v[tri[2]] - v[tri[0]]).norm();
        deepest = std::max(deepest, wear[t]);
        ++t;
      }
      parts[part.mesh.name] = {{"wear_volume_m3", volume}, {"max_wear_depth_m", deepest}};
    }
    s["wear"] = parts;
  }

  double wall_time() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count(); }

  void write_summary(const std::string& status, const SimulationError* failure)
  {
    // A run stopped after a step's forces and before their kick.
    if (correction_pending_) take_power_correction(half_step_power_correction(world_.particles, scene_.gravity));
    nlohmann::ordered_json s;
    s["status"] = status;
    s["millsim_version"] = millsim_version();
    s["kokkos_version"] = kokkos_version_string();
    s["execution_space"] = execution_space_name();
    s["threads"] = execution_space_concurrency();
    s["build_type"] = build_type();
    s["scene_file"] = scene_.resolved.file;
    s["started_at"] = started_at_;
    s["particles"] = world_.particles.size();
    if (scene_.particles && scene_.particles->restart_from) {
      s["restart_from"] = *scene_.particles->restart_from;
      s["restart_frame_time_s"] = *world_.insertion.saved_time;
      s["particle_mass_kg"] = world_.insertion.mass;
    } else if (scene_.particles) {
      s["inserted_mass_kg"] = world_.insertion.mass;
      s["packing_fraction"] = world_.insertion.packing_fraction;
    }
    s["time_step_s"] = dt_;
    s["steps"] = status == "completed" ? total_steps_ : last_output_step_;
    s["simulated_time_s"] = (status == "completed" ? total_steps_ : last_output_step_) * dt_;
    s["end_time_s"] = scene_.end_time;
    s["outputs"] = results_ ? results_->frame_count() : 0;
    s["wall_time_s"] = wall_time();
    if (dem_) {
      s["neighbor_rebuilds"] = dem_->rebuild_count();
      s["collisions"] = total_collisions_;
      s["particle_steps_per_second"] = wall_time() > 0 ? world_.particles.size() * static_cast<double>(s["steps"].get<long long>()) / wall_time() : 0.0;
    }
    add_mill_summary(s, status);
    if (fluid_) fluid_->add_summary(s);
    nlohmann::ordered_json phases = nlohmann::ordered_json::object();
    for (const auto& [name, seconds] : timers_.phases()) phases[name] = seconds;
    s["phase_times_s"] = phases;
    if (interrupted_by_)
      s["interrupted"] = {{"signal", signal_name(interrupted_by_)}, {"step", last_output_step_}, {"time_s", last_output_step_ * dt_}};
    if (failure) {
      s["error"] = {{"step", failure->step()},
                    {"time_s", failure->time()},
                    {"entity", failure->entity()},
                    {"cause", failure->cause()},
                    {"last_complete_output_step", last_output_step_}};
    }
    io::write_text_atomically(options_.output_directory / "summary.json", s.dump(2) + "\n");
  }

  const scene::Scene& scene_;
  const RunOptions& options_;
  std::ostream& log_;
  const double dt_;
  const long long total_steps_;
  const long long steps_per_output_;
  const std::chrono::steady_clock::time_point started_;
  const std::string started_at_;
  World world_;
  std::optional<dem::DemModel> dem_;
  std::optional<PowerMeter> power_;
  std::optional<FluidRun> fluid_;
  long long total_collisions_ = 0;
  PhaseTimers timers_;
  std::optional<io::ResultsWriter> results_;
  std::optional<io::TimeseriesWriter> timeseries_;
  int interrupted_by_ = 0;  // the signal that stopped the run (InterruptionGuard), or 0
  bool half_kick_deferred_ = false;  // the particles' velocities are half a step behind (advance)
  bool correction_pending_ = false;  // the last step's absorbed work awaits its half-step correction (take_power_correction)
  long long last_output_step_ = 0;
};

}  // namespace

RunResult run_simulation(const scene::Scene& scene, const RunOptions& options, std::ostream& log)
{
  return Run(scene, options, log).execute();
}

}  // namespace millsim::run
