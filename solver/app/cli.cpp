#include "cli.hpp"

#include "kernels/types.hpp"
#include "solver/build_info.hpp"
#include "solver/dem/insertion.hpp"
#include "solver/dem/saved_bed.hpp"
#include "solver/errors.hpp"
#include "solver/run/interruption.hpp"
#include "solver/run/simulation.hpp"
#include "solver/scene/scene.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>

#include <fcntl.h>
#include <unistd.h>

namespace millsim::app {

namespace fs = std::filesystem;

namespace {

// The mesh parts as `millsim check` lists them: triangles per part, and the
// mill's enclosed and chamber volumes.
std::string mesh_summary(const dem::MeshParts& meshes)
{
  std::string text = "\n# Mesh parts:";
  std::size_t total = 0;
  for (const auto& part : meshes.parts) {
    text += " " + part.mesh.name + " (" + std::to_string(part.mesh.triangles.size()) + (part.rotation.turns() ? " triangles, turning)" : " triangles)");
    total += part.mesh.triangles.size();
  }
  char line[256];
  std::snprintf(line, sizeof line, "; %zu triangles in all.\n", total);
  text += line;
  if (meshes.enclosed_volume > 0) {
    std::snprintf(line, sizeof line,
                  "# The mill encloses %.4g L; shaft and discs leave %.4g L for media and fluid; inlet %.3g cm², outlet %.3g cm² "
                  "(marked triangles).\n",
                  1e3 * meshes.enclosed_volume, 1e3 * meshes.chamber_volume, 1e4 * meshes.inlet_area, 1e4 * meshes.outlet_area);
    text += line;
  }
  return text;
}

// Kokkos for the lifetime of a subcommand that launches kernels.
class KokkosSession {
public:
  KokkosSession(bool manage, int threads) : manage_(manage)
  {
    if (manage_) initialize_kokkos(threads);
  }
  ~KokkosSession()
  {
    if (manage_) Kokkos::finalize();
  }
  KokkosSession(const KokkosSession&) = delete;
  KokkosSession& operator=(const KokkosSession&) = delete;

private:
  bool manage_;
};

void print_info(std::ostream& out)
{
  const auto line = [&](const std::string& key, const std::string& value) {
    std::string padded = key + ":";
    padded.resize(std::max<std::size_t>(padded.size() + 1, 18), ' ');
    out << padded << value << "\n";
  };
  line("millsim", millsim_version());
  line("build type", build_type());
  line("Kokkos", kokkos_version_string());
  line("execution space", execution_space_name());
  line("threads", std::to_string(execution_space_concurrency()));
  for (const auto& [name, value] : build_features()) line(name, value);
}

// The run directory is checked before any work starts: a directory, or one
// that can be created, that millsim can write into (probed with a file, which
// also catches read-only mounts and a root that permissions do not stop).
// What this check creates it removes again, so a scene refused later (its
// particles do not fit) leaves nothing behind; the run makes the directory
// when it starts writing.
fs::path checked_output_directory(const std::string& requested, const std::string& scene_file)
{
  const fs::path directory = requested.empty() ? fs::path("runs") / fs::path(scene_file).stem() : fs::path(requested);
  std::error_code error;
  if (fs::exists(directory, error) && !fs::is_directory(directory, error))
    throw InputError(InputIssue{"command line", 0, "--out", directory.string(), "expected a directory, and this is a file"});
  fs::path created;  // the outermost folder that does not exist yet
  for (fs::path p = fs::absolute(directory, error); !p.empty() && !fs::exists(p, error); p = p.parent_path()) {
    created = p;
    if (p == p.parent_path()) break;
  }
  fs::create_directories(directory, error);
  if (error)
    throw InputError(InputIssue{"command line", 0, "--out", directory.string(), "expected a directory millsim can create: " + error.message()});
  const fs::path probe = directory / (".millsim-write-test." + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  const std::string reason = fd < 0 ? std::strerror(errno) : "";
  if (fd >= 0) {
    ::close(fd);
    fs::remove(probe, error);
  }
  if (!created.empty()) fs::remove_all(created, error);
  if (fd < 0)
    throw InputError(InputIssue{"command line", 0, "--out", directory.string(), "expected a directory millsim can write into: " + reason});
  return directory;
}

}  // namespace

int run_cli(int argc, const char* const* argv, const CliEnvironment& env)
{
  CLI::App app{"millsim " + millsim_version() + ": simulator of wet stirred media mills (DEM + PFEM + rigid FEM shells)", "millsim"};
  app.require_subcommand(1, 1);
  app.set_version_flag("--version", millsim_version());
  app.footer("Exit status: 0 success, 1 other error, 2 invalid input, 3 numerical failure detected.");

  std::string scene_file, out_dir;
  std::vector<std::string> overrides;
  bool quiet = false;
  int threads = 0;
  // CLI::PositiveNumber's own message names the range of a double.
  const CLI::Validator thread_count(
      [](std::string& text) {
        std::istringstream in(text);
        int n = 0;
        if (in >> n && in.eof() && n >= 1) return std::string();
        return "expected a whole number of threads, at least 1; got " + text;
      },
      "N>=1");

  CLI::App* run = app.add_subcommand("run", "Run a scene and write the run directory");
  run->add_option("scene", scene_file, "Scene file (TOML, SI units)")->required();
  run->add_option("--out,-o", out_dir, "Run directory (default: runs/<scene file stem>)");
  run->add_option("--set", overrides, "Override a scene key: key.path=value (repeatable)")->allow_extra_args(false);
  run->add_flag("--quiet,-q", quiet, "No progress line and no timing table");
  run->add_option("--threads", threads, "Kokkos threads (default: OMP_NUM_THREADS, else all cores)")->check(thread_count);

  CLI::App* check = app.add_subcommand("check", "Validate a scene and print it with every default filled in");
  check->add_option("scene", scene_file, "Scene file (TOML, SI units)")->required();
  check->add_option("--set", overrides, "Override a scene key: key.path=value (repeatable)")->allow_extra_args(false);

  CLI::App* info = app.add_subcommand("info", "Print version, Kokkos execution space, threads, build type and features");
  info->add_option("--threads", threads, "Kokkos threads (default: OMP_NUM_THREADS, else all cores)")->check(thread_count);

  CLI::App* reference = app.add_subcommand("scene-reference", "Print the scene key reference (docs/scene-reference.md) as Markdown");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    env.out << app.help();
    return exit_success;
  } catch (const CLI::CallForVersion&) {
    env.out << millsim_version() << "\n";
    return exit_success;
  } catch (const CLI::ParseError& e) {
    // No command, or a first word that is none: CLI11 says only that one is
    // required, so name the word and the commands here.
    const std::string first = argc > 1 ? argv[1] : "";
    const std::vector<CLI::App*> commands = app.get_subcommands({});
    const bool no_command = std::none_of(commands.begin(), commands.end(), [&](const CLI::App* c) { return c->get_name() == first; });
    if (no_command)
      env.err << "command line: expected a command: run, check, info or scene-reference"
              << (first.empty() ? std::string() : ", not '" + first + "'") << " (millsim --help)\n";
    else
      env.err << "millsim: " << e.what() << " (millsim --help lists the commands)\n";
    return exit_invalid_input;
  }

  try {
    if (reference->parsed()) {
      env.out << scene::scene_reference_markdown();
      return exit_success;
    }
    if (info->parsed()) {
      KokkosSession kokkos(env.manage_kokkos, threads);
      print_info(env.out);
      return exit_success;
    }
    const scene::Scene scene = scene::load_scene(scene_file, overrides);
    if (check->parsed()) {
      // Plan the insertion too: whether the particles fit is part of the scene.
      std::string report;
      const dem::MeshParts meshes = dem::build_mesh_parts(scene);
      if (!meshes.parts.empty()) report += mesh_summary(meshes);
      if (scene.particles && scene.particles->restart_from) {
        const dem::InsertionReport r = dem::load_saved_bed(scene).report;
        char text[320];
        std::snprintf(text, sizeof text, "\n# A run starts from the %zu particles (%.6g kg) that the earlier run saved at t = %.6g s\n"
                      "# and steps with a time step of %.6g s.\n", r.count, r.mass, *r.saved_time, scene.time_step);
        report += text;
      } else if (scene.particles) {
        const dem::MeshClearance clearance(meshes.parts);
        const dem::InsertionReport r = dem::insert_particles(scene, meshes.parts.empty() ? nullptr : &clearance).report;
        char text[320];
        std::snprintf(text, sizeof text,
                      "\n# A run inserts %zu particles (%.6g kg, packing fraction %.4f of particles.region, %zu lattice sites)\n"
                      "# and steps with a time step of %.6g s.\n",
                      r.count, r.mass, r.packing_fraction, r.lattice_sites, scene.time_step);
        report += text;
      }
      env.out << scene::resolved_scene_toml(scene.resolved, millsim_version()) << report;
      return exit_success;
    }
    run::RunOptions options;
    options.output_directory = checked_output_directory(out_dir, scene_file);
    options.show_progress = !quiet;
    options.progress_on_terminal = env.stderr_is_terminal;
    KokkosSession kokkos(env.manage_kokkos, threads);
    const run::RunResult result = run::run_simulation(scene, options, env.err);
    if (result.interrupted_by) {
      env.err << "millsim: interrupted by " << run::signal_name(result.interrupted_by) << " at step " << result.steps << ", t = "
              << result.simulated_time << " s; the outputs up to then are complete in " << options.output_directory.string() << "\n";
      env.out << options.output_directory.string() << "\n";
      return 128 + result.interrupted_by;  // the shell's status for a process ended by that signal
    }
    if (!quiet)
      env.err << "millsim: " << result.steps << " steps, " << result.simulated_time << " s simulated in " << result.wall_time
              << " s; results in " << options.output_directory.string() << "\n";
    env.out << options.output_directory.string() << "\n";
    return exit_success;
  } catch (const InputError& e) {
    for (const auto& issue : e.issues()) env.err << issue.message() << "\n";
    return exit_invalid_input;
  } catch (const SimulationError& e) {
    env.err << "millsim: " << e.what() << "\n";
    return exit_numerical_failure;
  } catch (const std::exception& e) {
    env.err << "millsim: error: " << e.what() << "\n";
    return exit_other_error;
  }
}

}  // namespace millsim::app
