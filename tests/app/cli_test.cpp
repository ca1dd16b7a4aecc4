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
}

TEST(Cli, OutputDirectoryThatIsAFileExitsTwo)
{
  const auto file = write_text(scratch_directory("outfile") / "taken", "x");
  const ProcessResult r = run_millsim({"run", ballistic_scene().string(), "--out", file.string(), "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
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
