// The whole path against a closed form: tests/scenes/ballistic.toml's beads
// fly ballistically (together, so they never touch),
// so every particle in every frame of results.h5 must sit at
// x0 + v0·t + ½·g·t² (velocity Verlet is exact for constant acceleration).

#include "process.hpp"
#include "solver/io/hdf5_file.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace millsim::testing {
namespace {

TEST(BallisticRun, EveryFrameMatchesTheClosedForm)
{
  const auto dir = scratch_directory("ballistic") / "run";
  const ProcessResult r = run_millsim({"run", ballistic_scene().string(), "--out", dir.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  io::Hdf5Handle results = io::open_hdf5_file((dir / "results.h5").string());
  const auto times = io::read_real_dataset(results.id(), "time");
  ASSERT_EQ(times.size(), 21u);  // t = 0 to 0.2 s every 0.01 s
  const auto x0 = io::read_real_dataset(results.id(), "frames/000000/particles/position");
  // ballistic.toml: v0 = (0.05, 0, 1) m/s, g = (0, 0, -9.81) m/s².
  const double v0[3] = {0.05, 0.0, 1.0}, g[3] = {0.0, 0.0, -9.81};
  for (std::size_t f = 0; f < times.size(); ++f) {
    const auto x = io::read_real_dataset(results.id(), frame_dataset(f, "particles/position"));
    ASSERT_EQ(x.size(), x0.size());
    const double t = times[f];
    for (std::size_t i = 0; i < x.size(); ++i) {
      const int d = static_cast<int>(i % 3);
      // Round-off only: 2000 steps × a few ulps of 0.1 m ≈ 1e-13 m; 1e-12 m
      // leaves a margin of 10.
      EXPECT_NEAR(x[i], x0[i] + v0[d] * t + 0.5 * g[d] * t * t, 1e-12) << "frame " << f << " value " << i;
    }
  }
}

}  // namespace
}  // namespace millsim::testing
