// A run stopped from outside (docs/outputs.md, "Nothing half-written";
// docs/cli.md, "Exit status"): the ballistic scene, writing a frame every 10
// steps, is stopped once a reader polling its results.h5 has seen a given
// number of output times.
//  - Killed (SIGKILL) at an arbitrary moment, it keeps its last complete
//    outputs: every file of the run directory is whole, and every frame it
//    lists holds the closed-form positions x0 + v0·t + ½·g·t²
//    (tests/scenes/ballistic.toml). The reader's polls during the run check
//    the other half of the claim: a reader never finds a partly written
//    results.h5.
//  - Interrupted (SIGINT, SIGTERM), it stops after the step it is in, with an
//    output of that step, says so in summary.json and exits 128 + the signal.

#include "process.hpp"
#include "solver/io/hdf5_file.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>

#include <algorithm>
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

// Starts the ballistic run into `dir` with the given overrides, its output
// discarded; 0 if it cannot.
pid_t start_run(const fs::path& dir, const std::vector<std::string>& overrides)
{
  const std::string scene = ballistic_scene().string(), out = dir.string();
  std::vector<std::string> arguments{MILLSIM_EXECUTABLE, "run", scene, "--out", out, "--quiet"};
  for (const auto& o : overrides) arguments.insert(arguments.end(), {"--set", o});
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
  return pid;
}

// Polls the run's results.h5 until it lists `outputs` times; each poll must
// find it whole. Returns the number of polls that found one, 0 if the run
// ended first or took more than 120 s.
int wait_for_outputs(pid_t pid, const fs::path& dir, long outputs)
{
  int polls = 0, status = 0;
  const auto results = dir / "results.h5";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  for (;;) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      ADD_FAILURE() << "the run ended before it had written " << outputs << " outputs";
      return 0;
    }
    if (fs::exists(results)) {
      const long n = listed_outputs(results);
      EXPECT_GE(n, 1) << "a reader found results.h5 incomplete while the run went on";
      ++polls;
      if (n >= outputs) return polls;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      ADD_FAILURE() << "no " << outputs << " outputs within 120 s";
      return 0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

// The largest distance (m) of output f's positions from the closed form
// x0 + v0·t + ½·g·t² of ballistic.toml (v0 = (0.05, 0, 1) m/s,
// g = (0, 0, −9.81) m/s²); infinite if the frame is not all there.
double distance_from_flight(const io::Hdf5Handle& results, long f)
{
  const auto times = io::read_real_dataset(results.id(), "time");
  const auto x0 = io::read_real_dataset(results.id(), "frames/000000/particles/position");
  char path[64];
  std::snprintf(path, sizeof path, "frames/%06ld/particles/position", f);
  const auto x = io::read_real_dataset(results.id(), path);
  if (x.size() != x0.size() || x0.empty()) return INFINITY;
  const double v0[3] = {0.05, 0.0, 1.0}, g[3] = {0.0, 0.0, -9.81};
  const double t = times.at(static_cast<std::size_t>(f));
  double worst = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const int d = static_cast<int>(i % 3);
    worst = std::max(worst, std::abs(x[i] - (x0[i] + v0[d] * t + 0.5 * g[d] * t * t)));
  }
  return worst;
}

// Round-off of velocity Verlet over at most 2000 steps (as in
// ballistic_run_test.cpp): 1e-12 m leaves a margin of 10.
constexpr double flight_tolerance = 1e-12;

TEST(StoppedRun, KilledItKeepsEveryOutputItHadCompletedWhole)
{
  for (const long outputs : {3L, 40L, 100L}) {
    SCOPED_TRACE("killed after " + std::to_string(outputs) + " outputs");
    const auto dir = scratch_directory("killed_" + std::to_string(outputs)) / "run";
    // ballistic.toml: 2000 steps of 0.1 ms; a frame every 1 ms gives 201,
    // and most of the run is writing them.
    const pid_t pid = start_run(dir, {"output.interval=0.001"});
    ASSERT_GT(pid, 0);
    EXPECT_GT(wait_for_outputs(pid, dir, outputs), 0);
    // A few more milliseconds, different for each run, so that the kill
    // falls at some other point of the writing cycle each time.
    std::this_thread::sleep_for(std::chrono::milliseconds(outputs % 7));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the run was not the one killed";

    // results.h5: whole, at least the outputs the reader saw, each frame it
    // links to complete and on the closed form.
    const long n = listed_outputs(dir / "results.h5");
    ASSERT_GE(n, outputs);
    io::Hdf5Handle results = io::open_hdf5_file((dir / "results.h5").string());
    for (long f = 0; f < n; ++f) EXPECT_LT(distance_from_flight(results, f), flight_tolerance) << "output " << f;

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
      EXPECT_EQ(io::read_real_dataset(frame.id(), "particles/position").size(), 512u * 3) << file;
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

TEST(StoppedRun, InterruptedItEndsWithTheStepItWasStoppedAt)
{
  for (const int signal : {SIGINT, SIGTERM}) {
    const std::string name = signal == SIGINT ? "SIGINT" : "SIGTERM";
    SCOPED_TRACE(name);
    const auto dir = scratch_directory("interrupted_" + name) / "run";
    // 15 000 beads flying together (the region widened: still no contact), a
    // frame every 200 steps: about 95% of the run is stepping, and the signal
    // comes between outputs, where the velocities may be half a step behind.
    const pid_t pid = start_run(dir, {"particles.count=15000", "particles.region.lower=[0.003, 0.003, 0.01]",
                                      "particles.region.upper=[0.085, 0.097, 0.035]", "output.interval=0.02"});
    ASSERT_GT(pid, 0);
    EXPECT_GT(wait_for_outputs(pid, dir, 2), 0);
    // Into the steps after that output (each about 1 ms here, 200 to the next
    // output), well clear of its writing and its fsyncs.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    kill(pid, signal);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << "the run did not end by itself";
    EXPECT_EQ(WEXITSTATUS(status), 128 + signal);

    const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
    EXPECT_EQ(summary["status"], "interrupted");
    EXPECT_EQ(summary["interrupted"]["signal"], name);
    const long long step = summary["interrupted"]["step"];
    EXPECT_LT(step, 2000);  // stopped early
    EXPECT_NE(step % 200, 0) << "stopped at a regular output: the case between outputs is not tested";
    EXPECT_EQ(summary["steps"], step);
    EXPECT_DOUBLE_EQ(summary["interrupted"]["time_s"].get<double>(), step * 1e-4);  // Δt of ballistic.toml

    // The last output is the step it stopped at, complete and on the closed form;
    // the outputs before it are the regular ones.
    io::Hdf5Handle results = io::open_hdf5_file((dir / "results.h5").string());
    const auto steps = io::read_real_dataset(results.id(), "step");
    ASSERT_GE(steps.size(), 2u);
    EXPECT_EQ(static_cast<long long>(steps.back()), step);
    EXPECT_EQ(summary["outputs"], steps.size());
    for (std::size_t f = 0; f + 1 < steps.size(); ++f) EXPECT_EQ(steps[f], 200.0 * f) << "output " << f;
    EXPECT_LT(distance_from_flight(results, static_cast<long>(steps.size()) - 1), flight_tolerance);
    // Its velocities are those of that step too (v0 + g·t; the integrator
    // may hold them half a step behind between outputs).
    const auto v = io::read_real_dataset(results.id(), frame_dataset(steps.size() - 1, "particles/velocity"));
    ASSERT_EQ(v.size(), 15000u * 3);
    const double v_end[3] = {0.05, 0.0, 1.0 - 9.81 * step * 1e-4};
    for (std::size_t i = 0; i < v.size(); ++i) EXPECT_NEAR(v[i], v_end[i % 3], 1e-12) << "velocity value " << i;  // round-off of ≤ 2000 kicks
    const std::string csv = slurp(dir / "timeseries.csv");
    EXPECT_EQ(count_lines(csv), steps.size() + 1) << "header + one row per output";
  }
}

}  // namespace
}  // namespace millsim::testing
