// The demo scene (scenes/demo.toml, what scripts/demo runs) through the whole
// path: 2000 beads fall into a closed box and settle. The test suite runs it
// because a change that every smaller test passed once failed here: a
// resting bed's vanishing rolling rotation overflowed the contact law and
// sent a bead through a wall at t = 0.298 s (docs/performance.md).
//
// What a settled bed must show, whatever the code: it completes; no energy
// appears (the walls are at rest and gravity is conservative, so the
// kinetic, rotational and potential energies sum to at most the initial
// potential energy, the contacts' elastic energy being left out of the sum
// and never negative); it comes to rest; every bead stays in the box with
// the small overlap its weight gives; and it packs as a random packing of
// frictional spheres does.

#include "process.hpp"
#include "solver/io/hdf5_file.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace millsim::testing {
namespace {

TEST(DemoRun, TheFallingBedSettlesAtRestInsideItsBox)
{
  const auto dir = scratch_directory("demo") / "run";
  const ProcessResult r = run_millsim({"run", demo_scene().string(), "--out", dir.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  ASSERT_EQ(summary["status"], "completed");
  ASSERT_EQ(summary["particles"], 2000);
  const double mass = summary["inserted_mass_kg"].get<double>();

  // No energy from nowhere. Before the first contact velocity Verlet is
  // exact under constant gravity, and from then on every contact dissipates
  // (ζ = 0.5): the sum may exceed its start only by the round-off of summing
  // 2000 beads' energies (about 1e-13 relative); 1e-10 leaves a margin.
  const std::vector<double> total = timeseries_column(dir, "total_energy");
  const std::vector<double> time = timeseries_column(dir, "time");
  // demo.toml: t = 0 to 0.3 s, every 0.01 s rounded to whole steps, and the end.
  ASSERT_GE(total.size(), 31u);
  EXPECT_NEAR(time.back(), 0.3, 4e-6);  // within one step, about 3.4 µs
  for (std::size_t f = 0; f < total.size(); ++f) EXPECT_LE(total[f], total.front() * (1.0 + 1e-10)) << "frame " << f;

  // At rest at the end: what is left in motion is a small part of the
  // potential energy the fall released. A bed still bouncing or sliding
  // at 0.3 s would keep percents of it; 1e-4 is far below that and far
  // above the creep of a damped resting bed.
  const std::vector<double> potential = timeseries_column(dir, "potential_energy");
  const double released = potential.front() - potential.back();
  ASSERT_GT(released, 0.0);
  const double moving = timeseries_column(dir, "kinetic_energy").back() + timeseries_column(dir, "rotational_energy").back();
  EXPECT_LT(moving, 1e-4 * released);

  // Inside the box (demo.toml: [0, 0.04] × [0, 0.04] × [0, 0.08] m), each
  // bead's centre at least 0.99 of its radius from every wall. At rest a
  // bead of the bottom layer carries at most the bed's weight shared by the
  // about (40/2.5)² = 256 beads of that layer, 0.064 kg·9.81 m/s²/256 ≈
  // 2.5 mN, which the wall's k_n ≈ 1e5 N/m (docs/dem.md) takes up in an
  // overlap of 2.5e-8 m, 2e-5 of a 1.25 mm radius: 1% is a margin of 500
  // for the bed's uneven load; a bead through a wall is far outside it.
  io::Hdf5Handle results = io::open_hdf5_file((dir / "results.h5").string());
  const std::size_t last = total.size() - 1;
  const auto x = io::read_real_dataset(results.id(), frame_dataset(last, "particles/position"));
  const auto radius = io::read_real_dataset(results.id(), frame_dataset(last, "particles/radius"));
  ASSERT_EQ(x.size(), 3 * radius.size());
  const double upper[3] = {0.04, 0.04, 0.08};
  double centre_height = 0.0, bead_volume = 0.0;
  for (std::size_t i = 0; i < radius.size(); ++i) {
    for (int d = 0; d < 3; ++d) {
      const double gap = std::min(x[3 * i + d], upper[d] - x[3 * i + d]);
      EXPECT_GE(gap, 0.99 * radius[i]) << "bead " << i << " axis " << d;
    }
    const double v = 4.0 / 3.0 * M_PI * radius[i] * radius[i] * radius[i];
    centre_height += v * x[3 * i + 2];
    bead_volume += v;
  }
  EXPECT_NEAR(bead_volume * 3900.0, mass, 1e-9 * mass);  // demo.toml: 3900 kg/m³; every inserted bead is still there

  // Packed as a random packing: a bed of height H and packing fraction φ
  // over the box's floor A has its centre of volume at H/2 with
  // H = V/(A·φ), so φ = V/(2·A·z̄). Random packings of equal frictional
  // spheres lie between random loose packing, 0.55 (Onoda & Liniger 1990),
  // and random close packing, 0.64 (Scott & Kilgour 1969; this narrow size
  // spread adds below 0.01). The walls and the free top loosen the layers
  // next to them: here a half diameter along 4 side walls of a 16-diameter
  // box and along the floor is about a fifth of the bed at some half to
  // three quarters of the bulk's packing, up to 10% off the mean, so the
  // lower bound is 0.50.
  const double mean_height = centre_height / bead_volume;
  const double packing = bead_volume / (2.0 * upper[0] * upper[1] * mean_height);
  EXPECT_GT(packing, 0.50);
  EXPECT_LT(packing, 0.65);
}

}  // namespace
}  // namespace millsim::testing
