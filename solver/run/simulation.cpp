#include "simulation.hpp"

#include "kernels/motion_integration.hpp"
#include "kernels/state_diagnostics.hpp"
#include "phase_timers.hpp"
#include "progress_meter.hpp"
#include "solver/build_info.hpp"
#include "solver/coupling/particle_transfer.hpp"
#include "solver/errors.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/io/results_writer.hpp"
#include "solver/io/timeseries_writer.hpp"
#include "world.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <ctime>

namespace millsim::run {

namespace fs = std::filesystem;

namespace {

// Removes what an earlier run left in the directory (only millsim's own
// files), so no stale frame can be mistaken for this run's.
void prepare_directory(const fs::path& directory)
{
  fs::create_directories(directory);
  for (const char* name : {"summary.json", "timeseries.csv", "results.h5", "results.xdmf", "scene.toml"}) fs::remove(directory / name);
  fs::remove_all(directory / "frames");
}

std::string utc_now()
{
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return text;
}

io::MeshSnapshot mesh_snapshot(const geometry::TriangleMesh& mesh)
{
  io::MeshSnapshot snapshot;
  snapshot.name = mesh.name;
  for (const auto& v : mesh.vertices) snapshot.vertices.insert(snapshot.vertices.end(), {v.x(), v.y(), v.z()});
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
      prepare_directory(options_.output_directory);
      io::write_text_atomically(options_.output_directory / "scene.toml", scene::resolved_scene_toml(scene_.resolved, millsim_version()));
      world_ = build_world(scene_);
      results_.emplace(options_.output_directory, millsim_version());
      timeseries_.emplace(options_.output_directory / "timeseries.csv", timeseries_columns);
    }
    ProgressMeter progress(log_, options_.show_progress, options_.progress_on_terminal, scene_.end_time, total_steps_,
                           scene_.progress_interval);
    try {
      write_output(0);
      for (long long step = 1; step <= total_steps_; ++step) {
        advance();
        const bool output = step % steps_per_output_ == 0 || step == total_steps_;
        if (output || step % scene_.check_interval == 0) check_state(step);
        if (output) write_output(step);
        progress.update(step * dt_, step);
      }
    } catch (const SimulationError& failure) {
      progress.finish(failure.time(), failure.step());
      write_summary("failed", &failure);
      throw;
    }
    progress.finish(total_steps_ * dt_, total_steps_);
    write_summary("completed", nullptr);
    if (options_.show_progress) timers_.print_table(log_, wall_time());
    return {total_steps_, total_steps_ * dt_, wall_time()};
  }

private:
  // Velocity Verlet: kick, drift, forces at the new positions, kick. Until the
  // contact model lands the only force is gravity, applied in the kicks.
  void advance()
  {
    auto timer = timers_.measure("integrate");
    half_kick(world_.particles, scene_.gravity, dt_);
    drift(world_.particles, dt_);
    clear_forces(world_.particles);
    half_kick(world_.particles, scene_.gravity, dt_);
  }

  void check_state(long long step)
  {
    auto timer = timers_.measure("failure checks");
    const int bad = first_non_finite_particle(world_.particles);
    if (bad >= 0)
      throw SimulationError(step, step * dt_, "particle " + std::to_string(coupling::particle_id_at(world_.particles, bad)),
                            "non-finite position or velocity (NaN or infinity): the state is lost");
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
    frame.point_sets.push_back(coupling::particle_snapshot(world_.particles));
    for (const auto& wall : world_.walls) frame.meshes.push_back(mesh_snapshot(wall));
    results_->write(frame);
    const double total = totals.translational_kinetic_energy + totals.rotational_kinetic_energy + totals.potential_energy;
    timeseries_->add_row({t, static_cast<double>(step), totals.translational_kinetic_energy, totals.rotational_kinetic_energy,
                          totals.potential_energy, total, totals.momentum[0], totals.momentum[1], totals.momentum[2], totals.max_speed});
    last_output_step_ = step;
    write_summary("running", nullptr);
  }

  double wall_time() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count(); }

  void write_summary(const std::string& status, const SimulationError* failure)
  {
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
    s["time_step_s"] = dt_;
    s["steps"] = status == "completed" ? total_steps_ : last_output_step_;
    s["simulated_time_s"] = (status == "completed" ? total_steps_ : last_output_step_) * dt_;
    s["end_time_s"] = scene_.end_time;
    s["outputs"] = results_ ? results_->frame_count() : 0;
    s["wall_time_s"] = wall_time();
    nlohmann::ordered_json phases = nlohmann::ordered_json::object();
    for (const auto& [name, seconds] : timers_.phases()) phases[name] = seconds;
    s["phase_times_s"] = phases;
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
  PhaseTimers timers_;
  std::optional<io::ResultsWriter> results_;
  std::optional<io::TimeseriesWriter> timeseries_;
  long long last_output_step_ = 0;
};

}  // namespace

RunResult run_simulation(const scene::Scene& scene, const RunOptions& options, std::ostream& log)
{
  return Run(scene, options, log).execute();
}

}  // namespace millsim::run
