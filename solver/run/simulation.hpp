#pragma once
// One run of a validated scene: builds the world, steps it to end_time, and
// writes the run directory (scene.toml, summary.json, timeseries.csv,
// results.h5 + results.xdmf).

#include "solver/scene/scene.hpp"

#include <filesystem>
#include <ostream>
#include <string>

namespace millsim::run {

struct RunOptions {
  std::filesystem::path output_directory;
  bool show_progress = true;
  bool progress_on_terminal = false;  // redraw one line instead of printing lines
};

struct RunResult {
  long long steps = 0;
  double simulated_time = 0;  // s
  double wall_time = 0;       // s
  int interrupted_by = 0;     // SIGINT or SIGTERM if one stopped the run early (interruption.hpp), else 0
};

// Throws SimulationError (after recording it in summary.json) when the state
// goes bad; the outputs written before stay complete and readable. Stops
// after the current step, with an output of it, on SIGINT or SIGTERM.
RunResult run_simulation(const scene::Scene& scene, const RunOptions& options, std::ostream& log);

}  // namespace millsim::run
