// Dense insertion by growth (particles.initial_size_ratio): the spheres are
// inserted smaller and reach exactly the drawn sizes at growth_time, with
// mass ρ·(4/3)π·r³; a run without growth, same seed, draws the same sizes.

#include "process.hpp"
#include "solver/io/hdf5_file.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace millsim::testing {
namespace {

namespace fs = std::filesystem;

std::vector<double> frame_field(const fs::path& run, int frame, const std::string& field)
{
  char name[64];
  std::snprintf(name, sizeof name, "frames/frame_%06d.h5", frame);
  io::Hdf5Handle file = io::open_hdf5_file((run / name).string());
  return io::read_real_dataset(file.id(), "particles/" + field);
}

TEST(Growth, SpheresInsertedSmallReachTheirDrawnSizes)
{
  const fs::path bed = fs::path(MILLSIM_SOURCE_DIR) / "tests" / "scenes" / "small_bed.toml";
  const auto dir = scratch_directory("growth");
  ASSERT_EQ(run_millsim({"run", bed.string(), "--out", (dir / "full").string(), "--quiet"}).exit_code, 0);
  ASSERT_EQ(run_millsim({"run", bed.string(), "--out", (dir / "grown").string(), "--quiet", "--set", "particles.initial_size_ratio=0.8",
                         "--set", "particles.growth_time=0.03"})
                .exit_code,
            0);
  const std::vector<double> drawn = frame_field(dir / "full", 0, "radius");
  const std::vector<double> inserted = frame_field(dir / "grown", 0, "radius");
  const std::vector<double> grown = frame_field(dir / "grown", 8, "radius");  // t = 0.08 s, after the growth
  const std::vector<double> mass = frame_field(dir / "grown", 8, "mass");
  ASSERT_EQ(drawn.size(), 200u);
  ASSERT_EQ(grown.size(), drawn.size());
  for (std::size_t i = 0; i < drawn.size(); ++i) {
    // One multiplication by the ratio: within an ulp of a 1e-3 m radius
    // (2e-19 m); 1e-15 m leaves room for the ratio applied in other steps.
    EXPECT_NEAR(inserted[i], 0.8 * drawn[i], 1e-15) << i;
    // The growth is a product of per-step factors: round-off of 1e-16 per
    // step over the 3000 steps of growth.
    EXPECT_NEAR(grown[i], drawn[i], 1e-12 * drawn[i]) << i;
    // The mass is formed from the grown radius (SolidMaterial::mass:
    // ρ·(4/3)π·r³), so it carries three times the radius's 1e-12 relative
    // through r³, plus a few roundings of the formula: 1e-11.
    EXPECT_NEAR(mass[i], 3900 * 4.0 / 3.0 * M_PI * std::pow(drawn[i], 3), 1e-11 * mass[i]) << i;
  }
}

}  // namespace
}  // namespace millsim::testing
