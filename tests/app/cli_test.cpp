// The millsim command as a user meets it: exit codes, one-line messages for
// bad input, `check`, `info`, and the command-line errors.

#include "../solver/bad_scene_cases.hpp"
#include "kernels/types.hpp"
#include "process.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace millsim::testing {
namespace {

class CheckBadScene : public ::testing::TestWithParam<BadSceneCase> {};

TEST_P(CheckBadScene, ExitsTwoWithOneLineNamingTheKey)
{
  const auto& c = GetParam();
  const auto file = write_text(scratch_directory("check") / (c.name + ".toml"), c.scene);
  std::vector<std::string> arguments = {"check", file.string()};
  for (const auto& o : c.overrides) arguments.insert(arguments.end(), {"--set", o});
  const ProcessResult r = run_millsim(arguments);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(c.key), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(c.from_set ? std::string("--set") : file.string()), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << "nothing is printed as a result: " << r.out;
}

INSTANTIATE_TEST_SUITE_P(EveryKind, CheckBadScene, ::testing::ValuesIn(bad_scene_cases()), [](const auto& info) { return info.param.name; });

TEST(Cli, RunRefusesABadSceneBeforeAnyWork)
{
  const auto dir = scratch_directory("refuse");
  const auto file = write_text(dir / "bad.toml", edit("density = 3900.0", "density = -1.0"));
  const ProcessResult r = run_millsim({"run", file.string(), "--out", (dir / "run").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "run")) << "no run directory is made for a bad scene";
}

TEST(Cli, CheckPrintsTheResolvedSceneWithOverrides)
{
  const ProcessResult r = run_millsim({"check", ballistic_scene().string(), "--set", "simulation.time_step=2e-4", "--set", "output.interval=0.02"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("time_step = 0.0002"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("interval = 0.02"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("progress_interval = 5.0"), std::string::npos) << "defaults are filled in: " << r.out;
}

// The demo derives its step (time_step_factor); --set of the other key of
// the pair switches it over instead of giving both. From --set both stay
// refused, named as --set's.
TEST(Cli, SetOfOneOfTwoExclusiveKeysReplacesTheFilesOther)
{
  const ProcessResult r = run_millsim({"check", demo_scene().string(), "--set", "simulation.time_step=1e-5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("time_step = 1e-05"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("time_step_factor"), std::string::npos) << r.out;
  const ProcessResult both =
      run_millsim({"check", demo_scene().string(), "--set", "simulation.time_step=1e-5", "--set", "simulation.time_step_factor=0.1"});
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.err.find("--set: simulation.time_step_factor = 0.1: expected either"), std::string::npos) << both.err;
}

// One line per problem, for --set as for the file.
TEST(Cli, EveryMalformedSetIsReported)
{
  const ProcessResult r = run_millsim({"check", demo_scene().string(), "--set", "simulation.time_step", "--set", "=3"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;
  EXPECT_NE(r.err.find("--set: simulation.time_step is missing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not '=3'"), std::string::npos) << r.err;
}

TEST(Cli, InfoReportsTheExecutionSpaceAndThreads)
{
  const ProcessResult r = run_millsim({"info"}, "OMP_NUM_THREADS=2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("execution space:  " + execution_space_name()), std::string::npos) << r.out;
  // The OpenMP build runs on OMP_NUM_THREADS threads, the Serial build on one.
  const std::string threads = execution_space_name() == "Serial" ? "1" : "2";
  EXPECT_NE(r.out.find("threads:          " + threads + "\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Kokkos:           " + kokkos_version_string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("build type:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("HDF5:"), std::string::npos) << r.out;
}

TEST(Cli, CommandLineMistakesExitTwo)
{
  for (const std::vector<std::string>& arguments :
       {std::vector<std::string>{}, {"frobnicate"}, {"run"}, {"run", ballistic_scene().string(), "--threads", "0"}, {"check", ballistic_scene().string(), "--bogus"}}) {
    const ProcessResult r = run_millsim(arguments);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const ProcessResult r = run_millsim({"run", ballistic_scene().string(), "--threads", "0"});
  EXPECT_NE(r.err.find("at least 1"), std::string::npos) << r.err;
  const ProcessResult unknown = run_millsim({"frobnicate", "x.toml"});
  EXPECT_NE(unknown.err.find("command line: expected a command: run, check, info or scene-reference, not 'frobnicate'"), std::string::npos)
      << unknown.err;
}

TEST(Cli, OutputDirectoryThatIsAFileExitsTwo)
{
  const auto file = write_text(scratch_directory("outfile") / "taken", "x");
  const ProcessResult r = run_millsim({"run", ballistic_scene().string(), "--out", file.string(), "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
}

// A folder that exists but takes no files, even from root: /proc/self (the
// process's own entry, which no one can create files in).
TEST(Cli, OutputDirectoryThatCannotBeWrittenExitsTwoBeforeAnyWork)
{
  const ProcessResult r = run_millsim({"run", ballistic_scene().string(), "--out", "/proc/self", "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("--out = /proc/self: expected a directory millsim can write into"), std::string::npos) << r.err;
}

TEST(Cli, SceneFileThatIsADirectoryExitsTwo)
{
  const auto dir = scratch_directory("scene_dir") / "scene.toml";
  std::filesystem::create_directories(dir);
  const ProcessResult r = run_millsim({"check", dir.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(dir.string() + ": expected a readable TOML scene file; it is a directory"), std::string::npos) << r.err;
}

// Insertion refuses the count only after the scene has been read: the run
// directory (two levels of it new here) must not be left behind.
TEST(Cli, ARunRefusedAtInsertionLeavesNoDirectory)
{
  const auto dir = scratch_directory("refused_late");
  const ProcessResult r =
      run_millsim({"run", ballistic_scene().string(), "--out", (dir / "new" / "run").string(), "--set", "particles.count=1000000"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("particles.count"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "new")) << "the folders made to check --out are removed again";
}

// 30 discs make 32 parts with casing and shaft; one STL wall more is one
// beyond what the mesh kernel's torque reduction holds.
TEST(Cli, MoreMeshPartsThanTheKernelHoldsExitTwo)
{
  const auto dir = scratch_directory("parts");
  write_text(dir / "tetra.stl",
             "solid t\n"
             "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 0.01 0\nvertex 0.01 0 0\nendloop\nendfacet\n"
             "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 0.01 0 0\nvertex 0 0 0.01\nendloop\nendfacet\n"
             "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 0.01\nvertex 0 0.01 0\nendloop\nendfacet\n"
             "facet normal 1 1 1\nouter loop\nvertex 0.01 0 0\nvertex 0 0.01 0\nvertex 0 0 0.01\nendloop\nendfacet\n"
             "endsolid t\n");
  const auto scene = write_text(dir / "parts.toml",
                                "[simulation]\nend_time = 0.01\ntime_step = 1e-5\n\n[power]\nwindow_start = 0.0\n\n[materials.steel]\ndensity = 7800.0\n\n"
                                "[mill]\nmaterial = \"steel\"\nchamber_height = 0.4\ndisc_count = 30\ndisc_spacing = 0.01\n"
                                "disc_thickness = 0.005\n\n[mesh_walls.baffle]\nfile = \"tetra.stl\"\nmaterial = \"steel\"\n");
  const ProcessResult r = run_millsim({"check", scene.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("mesh_walls = {table}: expected at most 32 mesh parts in all"), std::string::npos) << r.err;
}

TEST(Cli, HelpAndVersionExitZero)
{
  EXPECT_EQ(run_millsim({"--help"}).exit_code, 0);
  const ProcessResult v = run_millsim({"--version"});
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.out.find(MILLSIM_TEST_VERSION), std::string::npos) << v.out;
}

}  // namespace
}  // namespace millsim::testing
