// `millsim run` end to end: the run directory holds every output, a detected
// numerical failure exits 3 and keeps the last complete output readable, the
// progress line appears, and a run repeats exactly.

#include "process.hpp"
#include "solver/io/hdf5_file.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace millsim::testing {
namespace {

namespace fs = std::filesystem;

TEST(RunDirectory, DemoWritesEveryOutput)
{
  const auto dir = scratch_directory("demo") / "run";
  const ProcessResult r = run_millsim({"run", ballistic_scene().string(), "--out", dir.string(), "--quiet"}, "OMP_NUM_THREADS=2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << "--quiet prints nothing on stderr: " << r.err;
  EXPECT_EQ(r.out, dir.string() + "\n") << "stdout names the run directory";
  for (const char* name : {"scene.toml", "summary.json", "timeseries.csv", "spectrum.csv", "results.h5", "results.xdmf"})
    EXPECT_TRUE(fs::exists(dir / name)) << name;

  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(summary["status"], "completed");
  // ballistic.toml: 0.2 s at 1e-4 s per step, output every 0.01 s from t = 0.
  EXPECT_EQ(summary["steps"], 2000);
  EXPECT_DOUBLE_EQ(summary["simulated_time_s"].get<double>(), 0.2);
  EXPECT_EQ(summary["outputs"], 21);
  EXPECT_EQ(summary["particles"], 512);
  for (const char* key : {"millsim_version", "execution_space", "threads", "wall_time_s", "phase_times_s"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_TRUE(summary["phase_times_s"].contains("integrate"));
  EXPECT_TRUE(summary["phase_times_s"].contains("output"));

  const std::string csv = slurp(dir / "timeseries.csv");
  EXPECT_EQ(csv.rfind("time [s],step [-],kinetic_energy [J]", 0), 0u) << "header names columns with units";
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 22) << "header + one row per output";

  // The resolved scene re-runs: `millsim check` accepts it.
  EXPECT_EQ(run_millsim({"check", (dir / "scene.toml").string()}).exit_code, 0);
}

// One bead in a large empty box, at `velocity` (m/s) with `gravity` (m/s²)
// along x; runaway detection scans every step against 100 m/s.
std::string one_bead_scene(double velocity, double gravity)
{
  return R"(
[simulation]
end_time = 1e-3
time_step = 1e-6
gravity = [)" + std::to_string(gravity) + R"(, 0.0, 0.0]
check_interval = 1
max_speed = 100.0
[output]
interval = 5e-4
[domain]
lower = [-1.0, -1.0, -1.0]
upper = [1.0, 1.0, 1.0]
[materials.bead]
density = 3900.0
[particles]
material = "bead"
count = 1
initial_velocity = [)" + std::to_string(velocity) + R"(, 0.0, 0.0]
[particles.region]
lower = [0.0, 0.0, 0.0]
upper = [0.002, 0.002, 0.002]
[particles.sizes.beads]
diameter_min = 2e-3
diameter_max = 2e-3
)";
}

TEST(RunDirectory, NumericalFailureExitsThreeAndKeepsTheLastCompleteOutput)
{
  const auto dir = scratch_directory("failure");
  // Launched at 1 m/s and pushed at 2e8 m/s²: 201 m/s after the first step,
  // twice simulation.max_speed, so the runaway detector stops the run at
  // step 1, after the output at t = 0 was written.
  const auto scene = write_text(dir / "runaway.toml", one_bead_scene(1.0, 2e8));
  const ProcessResult r = run_millsim({"run", scene.string(), "--out", (dir / "run").string(), "--quiet"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("numerical failure at step 1, t = 1e-06 s, particle 0: runaway kinetic energy"), std::string::npos) << r.err;
  const auto summary = nlohmann::json::parse(slurp(dir / "run" / "summary.json"));
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_EQ(summary["error"]["step"], 1);
  EXPECT_EQ(summary["error"]["last_complete_output_step"], 0);
  // The output at t = 0 is complete and readable.
  io::Hdf5Handle results = io::open_hdf5_file((dir / "run" / "results.h5").string());
  EXPECT_EQ(io::read_real_dataset(results.id(), "time"), std::vector<double>{0.0});
  const auto x = io::read_real_dataset(results.id(), "frames/000000/particles/position");
  ASSERT_EQ(x.size(), 3u);
  EXPECT_DOUBLE_EQ(x[0], 0.001);  // the lattice site: one radius from the region's corner (+0.1% clearance)
}

// A bead that starts at ten times simulation.max_speed is the scene's
// mistake: refused as input, before any output of the bad state.
TEST(RunDirectory, AnInitialSpeedAboveTheLimitIsRefusedBeforeAnyOutput)
{
  const auto dir = scratch_directory("fast_start");
  const auto scene = write_text(dir / "fast.toml", one_bead_scene(1000.0, 0.0));
  const ProcessResult r = run_millsim({"run", scene.string(), "--out", (dir / "run").string(), "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("simulation.max_speed = 100.0: expected above every speed at t = 0, and particle 0 starts faster"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "run")) << "nothing is written";
}

TEST(RunDirectory, AForcedTooLargeTimeStepIsStoppedByTheOverlapDetector)
{
  // c_t = 1.5, above the single-contact stability limit (0.874) and forced:
  // the settling bed blows up and the run must stop with exit 3, not finish.
  const auto dir = scratch_directory("unstable") / "run";
  const auto bed = std::filesystem::path(MILLSIM_SOURCE_DIR) / "tests" / "scenes" / "small_bed.toml";
  const ProcessResult refused = run_millsim({"check", bed.string(), "--set", "simulation.time_step_factor=1.5"});
  EXPECT_EQ(refused.exit_code, 2) << "without force_time_step the step is refused";
  const ProcessResult r = run_millsim({"run", bed.string(), "--out", dir.string(), "--quiet", "--set", "simulation.time_step_factor=1.5",
                                       "--set", "simulation.force_time_step=true"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("exceeds contact.max_overlap_ratio"), std::string::npos) << r.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "summary.json"))["status"], "failed");
}

TEST(RunDirectory, ProgressLinesWhenNotQuiet)
{
  const auto dir = scratch_directory("progress");
  const ProcessResult r = run_millsim({"run", ballistic_scene().string(), "--out", (dir / "run").string(), "--set", "output.progress_interval=1e-6"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("steps/s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ETA"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("100.0%"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "no carriage returns when stderr is not a terminal";
  EXPECT_NE(r.err.find("wall time"), std::string::npos) << "the phase table closes the run";
}

TEST(RunDirectory, ARunRepeatsExactly)
{
  const auto dir = scratch_directory("repeat");
  ASSERT_EQ(run_millsim({"run", ballistic_scene().string(), "--out", (dir / "a").string(), "--quiet"}).exit_code, 0);
  ASSERT_EQ(run_millsim({"run", ballistic_scene().string(), "--out", (dir / "b").string(), "--quiet"}).exit_code, 0);
  EXPECT_EQ(slurp(dir / "a" / "timeseries.csv"), slurp(dir / "b" / "timeseries.csv"));
}

TEST(RunDirectory, ARerunReplacesTheEarlierRunsFrames)
{
  const auto dir = scratch_directory("rerun") / "run";
  ASSERT_EQ(run_millsim({"run", ballistic_scene().string(), "--out", dir.string(), "--quiet"}).exit_code, 0);
  write_text(dir / "frames" / "notes.txt", "the user's own file");
  ASSERT_EQ(run_millsim({"run", ballistic_scene().string(), "--out", dir.string(), "--quiet", "--set", "simulation.end_time=0.05"}).exit_code, 0);
  const auto files = std::distance(fs::directory_iterator(dir / "frames"), fs::directory_iterator());
  EXPECT_EQ(files, 7) << "t = 0 to 0.05 s every 0.01 s, none left from the longer run, and the user's file";
  EXPECT_TRUE(fs::exists(dir / "frames" / "notes.txt")) << "only millsim's own frames are removed";
}

}  // namespace
}  // namespace millsim::testing
