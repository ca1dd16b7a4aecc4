// Runs repeat exactly: at any thread count, and on the Serial and OpenMP
// backends. Forces are summed per particle over a neighbour list in a fixed
// order, the cell sort uses a total order, and no floating-point atomics are
// used, so trajectories are bitwise equal (only diagnostic sums such as the
// kinetic energy may differ in the last digits between thread counts).

#include "kernels/types.hpp"
#include "process.hpp"
#include "solver/io/hdf5_file.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

namespace millsim::testing {
namespace {

namespace fs = std::filesystem;

fs::path small_bed() { return fs::path(MILLSIM_SOURCE_DIR) / "tests" / "scenes" / "small_bed.toml"; }

// Every frame's particle positions and velocities, bitwise.
void expect_same_trajectories(const fs::path& a, const fs::path& b)
{
  io::Hdf5Handle ra = io::open_hdf5_file((a / "results.h5").string());
  io::Hdf5Handle rb = io::open_hdf5_file((b / "results.h5").string());
  const auto times = io::read_real_dataset(ra.id(), "time");
  ASSERT_EQ(times, io::read_real_dataset(rb.id(), "time"));
  ASSERT_GT(times.size(), 2u);
  for (std::size_t f = 0; f < times.size(); ++f) {
    for (const char* field : {"position", "velocity", "angular_velocity"}) {
      const std::string path = frame_dataset(f, std::string("particles/") + field);
      EXPECT_EQ(io::read_real_dataset(ra.id(), path), io::read_real_dataset(rb.id(), path)) << path;
    }
  }
}

TEST(Reproducibility, OneAndTwoThreadsGiveTheSameTrajectories)
{
  // The Serial build runs one thread whatever OMP_NUM_THREADS says: there
  // the two runs would be the same run.
  if (execution_space_name() == "Serial") GTEST_SKIP() << "one thread in the Serial build";
  const auto dir = scratch_directory("threads");
  ASSERT_EQ(run_millsim({"run", small_bed().string(), "--out", (dir / "one").string(), "--quiet"}, "OMP_NUM_THREADS=1").exit_code, 0);
  ASSERT_EQ(run_millsim({"run", small_bed().string(), "--out", (dir / "two").string(), "--quiet"}, "OMP_NUM_THREADS=2").exit_code, 0);
  expect_same_trajectories(dir / "one", dir / "two");
}

TEST(Reproducibility, SerialAndOpenMPBuildsGiveTheSameTrajectories)
{
  // scripts/test points MILLSIM_OTHER_BUILD at the other preset's millsim.
  const char* other = std::getenv("MILLSIM_OTHER_BUILD");
  if (!other || !fs::exists(other)) GTEST_SKIP() << "MILLSIM_OTHER_BUILD (the other backend's millsim) not set";
  const auto dir = scratch_directory("backends");
  ASSERT_EQ(run_millsim({"run", small_bed().string(), "--out", (dir / "this").string(), "--quiet"}, "OMP_NUM_THREADS=2").exit_code, 0);
  const std::string command = std::string("OMP_NUM_THREADS=2 ") + shell_quote(other) + " run " + shell_quote(small_bed().string()) +
                              " --out " + shell_quote((dir / "other").string()) + " --quiet >/dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  expect_same_trajectories(dir / "this", dir / "other");
}

TEST(Reproducibility, TheBedHasContactsAndRebuilds)
{
  // Guards the two tests above against passing on a scene where nothing
  // interesting happens.
  const auto dir = scratch_directory("bed") / "run";
  ASSERT_EQ(run_millsim({"run", small_bed().string(), "--out", dir.string(), "--quiet"}).exit_code, 0);
  const std::string csv = slurp(dir / "timeseries.csv");
  const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  std::vector<double> values;
  std::stringstream row(last);
  for (std::string cell; std::getline(row, cell, ',');) values.push_back(std::stod(cell));
  ASSERT_EQ(values.size(), 17u);
  // Floors that say each thing happens, well below what the bed has (no
  // measured value): its about 2.5 contacts per bead at the end
  // (small_bed.toml) are some 250 pairs; its 200 beads of 2.5 mm stand about
  // 7 mm deep on a 2 × 2 cm floor that alone holds some 60 of them; and a
  // rebuild comes each time a bead has moved half the skin (0.3 × 1.5 mm / 2
  // = 0.23 mm), some 40 times for the centimetre the top beads fall.
  EXPECT_GT(values[10], 50) << "particle contacts at the end";
  EXPECT_GT(values[12], 10) << "wall contacts at the end";
  EXPECT_GT(values[14], 5) << "neighbour-list rebuilds";
}

}  // namespace
}  // namespace millsim::testing
