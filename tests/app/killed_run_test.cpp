// A run killed at an arbitrary moment keeps its last complete outputs
// (docs/outputs.md, "Nothing half-written"): the ballistic scene, writing a
// frame every 10 steps, is killed with SIGKILL once a reader polling its
// results.h5 has seen a given number of output times. Every file of the run
// directory must then be whole, and every frame it lists must hold the
// closed-form positions x0 + v0·t + ½·g·t² (tests/scenes/ballistic.toml).
// The reader's polls during the run check the other half of the claim: a
// reader never finds a partly written results.h5.

#include "process.hpp"
#include "solver/io/hdf5_file.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <regex>
#include <set>
#include <thread>

extern char** environ;

namespace millsim::testing {
namespace {

namespace fs = std::filesystem;

// Output times listed in a results.h5, or -1 if it cannot be read whole.
long listed_outputs(const fs::path& results)
{
  try {
    io::Hdf5Handle file = io::open_hdf5_file(results.string());
    const auto time = io::read_real_dataset(file.id(), "time");
    const auto step = io::read_real_dataset(file.id(), "step");
    return time.size() == step.size() ? static_cast<long>(time.size()) : -1;
  } catch (const std::exception&) {
    return -1;
  }
}

std::size_t count_lines(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

// Starts the run, polls results.h5 until it lists `outputs` times, then kills
// the process. Returns the number of polls that found a results.h5.
int run_and_kill(const fs::path& dir, long outputs)
{
  const std::string scene = ballistic_scene().string(), out = dir.string();
  // ballistic.toml: 2000 steps of 0.1 ms; a frame every 1 ms gives 201.
  std::vector<std::string> arguments{MILLSIM_EXECUTABLE, "run", scene, "--out", out, "--quiet", "--set", "output.interval=0.001"};
  std::vector<char*> argv;
  for (auto& a : arguments) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, MILLSIM_EXECUTABLE, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    ADD_FAILURE() << "cannot start " << MILLSIM_EXECUTABLE << ": " << std::strerror(spawned);
    return 0;
  }

  int polls = 0, status = 0;
  const auto results = dir / "results.h5";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  for (;;) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      ADD_FAILURE() << "the run ended before it had written " << outputs << " outputs";
      return polls;
    }
    if (fs::exists(results)) {
      const long n = listed_outputs(results);
      EXPECT_GE(n, 1) << "a reader found results.h5 incomplete while the run went on";
      ++polls;
      if (n >= outputs) break;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      ADD_FAILURE() << "no " << outputs << " outputs within 120 s";
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  // A few more milliseconds, different for each run, so that the kill falls
  // at some other point of the writing cycle each time.
  std::this_thread::sleep_for(std::chrono::milliseconds(outputs % 7));
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the run was not the one killed";
  return polls;
}

TEST(KilledRun, KeepsEveryOutputItHadCompletedWhole)
{
  // ballistic.toml: v0 = (0.05, 0, 1) m/s, g = (0, 0, -9.81) m/s².
  const double v0[3] = {0.05, 0.0, 1.0}, g[3] = {0.0, 0.0, -9.81};
  for (const long outputs : {3L, 40L, 100L}) {
    SCOPED_TRACE("killed after " + std::to_string(outputs) + " outputs");
    const auto dir = scratch_directory("killed_" + std::to_string(outputs)) / "run";
    EXPECT_GT(run_and_kill(dir, outputs), 0);

    // results.h5: whole, at least the outputs the reader saw, each frame it
    // links to complete and on the closed form.
    const long n = listed_outputs(dir / "results.h5");
    ASSERT_GE(n, outputs);
    io::Hdf5Handle results = io::open_hdf5_file((dir / "results.h5").string());
    const auto times = io::read_real_dataset(results.id(), "time");
    const auto x0 = io::read_real_dataset(results.id(), "frames/000000/particles/position");
    ASSERT_EQ(x0.size(), 512u * 3);
    for (long f = 0; f < n; ++f) {
      char path[64];
      std::snprintf(path, sizeof path, "frames/%06ld/particles/position", f);
      const auto x = io::read_real_dataset(results.id(), path);
      ASSERT_EQ(x.size(), x0.size()) << path;
      const double t = times[static_cast<std::size_t>(f)];
      double worst = 0;
      for (std::size_t i = 0; i < x.size(); ++i) {
        const int d = static_cast<int>(i % 3);
        worst = std::max(worst, std::abs(x[i] - (x0[i] + v0[d] * t + 0.5 * g[d] * t * t)));
      }
      // Round-off of velocity Verlet over at most 2000 steps (as in
      // ballistic_run_test.cpp): 1e-12 m leaves a margin of 10.
      EXPECT_LT(worst, 1e-12) << path;
    }

    // The files written after results.h5 in each output (results.xdmf, then
    // timeseries.csv, then summary.json: simulation.cpp) hold n or n − 1
    // outputs, each whole.
    const std::string xdmf = slurp(dir / "results.xdmf");
    const std::string end = "</Xdmf>\n";
    ASSERT_GE(xdmf.size(), end.size());
    EXPECT_EQ(xdmf.substr(xdmf.size() - end.size()), end) << "results.xdmf is cut short";
    std::set<std::string> frame_files;
    const std::regex reference("frames/frame_[0-9]{6}\\.h5");
    for (auto it = std::sregex_iterator(xdmf.begin(), xdmf.end(), reference); it != std::sregex_iterator(); ++it)
      frame_files.insert(it->str());
    const long in_xdmf = static_cast<long>(frame_files.size());
    EXPECT_TRUE(in_xdmf == n || in_xdmf == n - 1) << in_xdmf << " frames in results.xdmf, " << n << " in results.h5";
    for (const auto& file : frame_files) {  // what ParaView will open
      io::Hdf5Handle frame = io::open_hdf5_file((dir / file).string());
      EXPECT_EQ(io::read_real_dataset(frame.id(), "particles/position").size(), x0.size()) << file;
    }

    const std::string csv = slurp(dir / "timeseries.csv");
    ASSERT_FALSE(csv.empty());
    EXPECT_EQ(csv.back(), '\n') << "timeseries.csv is cut short";
    const long rows = static_cast<long>(count_lines(csv)) - 1;
    EXPECT_TRUE(rows <= in_xdmf && rows >= n - 1) << rows << " rows, " << in_xdmf << " frames in results.xdmf";
    const std::size_t columns = static_cast<std::size_t>(std::count(csv.begin(), csv.begin() + csv.find('\n'), ',')) + 1;
    std::size_t from = 0;
    for (std::size_t end = csv.find('\n'); end != std::string::npos; from = end + 1, end = csv.find('\n', from))
      EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin() + from, csv.begin() + end, ',')) + 1, columns)
          << "timeseries.csv line " << csv.substr(from, end - from);

    const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));  // throws if cut short
    EXPECT_EQ(summary["status"], "running");  // what a killed run leaves: it never got to say otherwise

    // A run into the same directory clears what the killed one left,
    // including the temporaries of a write it was killed in (one is put
    // there, in case this kill fell between writes).
    write_text(dir / ".results.xdmf.tmp.999999", "<Xdmf");
    const ProcessResult rerun = run_millsim({"run", ballistic_scene().string(), "--out", dir.string(), "--quiet"});
    ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
    EXPECT_EQ(listed_outputs(dir / "results.h5"), 21);  // t = 0 to 0.2 s every 0.01 s
    for (const auto& folder : {dir, dir / "frames"})
      for (const auto& entry : fs::directory_iterator(folder))
        EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << "left behind: " << entry.path();
  }
}

}  // namespace
}  // namespace millsim::testing
