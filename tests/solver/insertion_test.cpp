// Insertion: no two spheres overlap, all lie inside the region and clear of
// the walls, a target mass is met to within half a bead, mixtures keep their
// mass fractions, and diameters follow their distribution.

#include "solver/dem/insertion.hpp"
#include "solver/scene/scene.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace millsim::dem {
namespace {

namespace fs = std::filesystem;

scene::Scene scene_from(const std::string& name, const std::string& particles)
{
  const fs::path file = fs::temp_directory_path() / ("millsim_insertion_" + name + ".toml");
  std::ofstream(file) << "[simulation]\nend_time = 1e-3\ntime_step = 1e-6\n"
                         "[domain]\nlower = [-0.05, -0.05, 0.0]\nupper = [0.05, 0.05, 0.1]\n"
                         "[materials.bead]\ndensity = 3900.0\n"
                      << particles;
  return scene::load_scene(file.string());
}

void expect_no_overlap(const Insertion& in)
{
  const auto& p = in.particles;
  for (std::size_t i = 0; i < p.radius.size(); ++i)
    for (std::size_t j = i + 1; j < p.radius.size(); ++j) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k) d2 += (p.position[i][k] - p.position[j][k]) * (p.position[i][k] - p.position[j][k]);
      ASSERT_GE(std::sqrt(d2), p.radius[i] + p.radius[j]) << "spheres " << i << " and " << j << " overlap";
    }
}

// Every sphere inside the box [lower, upper], its diameter within
// [d_min, d_max]; 1e-12 m is the round-off of placing a sphere on the
// boundary (coordinates of 0.1 m carry 1e-17 m per ulp).
void expect_inside_box(const Insertion& in, const std::array<double, 3>& lower, const std::array<double, 3>& upper, double d_min, double d_max)
{
  for (std::size_t i = 0; i < in.particles.radius.size(); ++i) {
    const auto& x = in.particles.position[i];
    const double r = in.particles.radius[i];
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(x[k] - r, lower[k] - 1e-12) << "sphere " << i;
      ASSERT_LE(x[k] + r, upper[k] + 1e-12) << "sphere " << i;
    }
    ASSERT_GE(2 * r, d_min) << "sphere " << i;
    ASSERT_LE(2 * r, d_max) << "sphere " << i;
  }
}

TEST(Insertion, AnnulusHoldsNonOverlappingSpheresInsideItAndAroundTheShaft)
{
  const auto s = scene_from("annulus", R"(
[particles]
material = "bead"
count = 1500
[particles.region]
shape = "cylinder"
base_center = [0.0, 0.0, 0.0]
height = 0.05
inner_radius = 0.01
outer_radius = 0.04
[particles.sizes.a]
distribution = "gaussian"
diameter_min = 2e-3
diameter_max = 3e-3
mean_diameter = 2.5e-3
std_diameter = 0.25e-3
)");
  const Insertion in = insert_particles(s);
  ASSERT_EQ(in.particles.radius.size(), 1500u);
  expect_no_overlap(in);
  double mass = 0, volume = 0;
  for (std::size_t i = 0; i < 1500; ++i) {
    const auto& x = in.particles.position[i];
    const double r = in.particles.radius[i], rho = std::hypot(x[0], x[1]);
    // Inside the annulus; 1e-12 m is the round-off of placing a sphere on
    // its boundary (coordinates of 0.05 m carry 1e-17 m per ulp).
    EXPECT_GE(rho - r, 0.01 - 1e-12);
    EXPECT_LE(rho + r, 0.04 + 1e-12);
    EXPECT_GE(x[2] - r, -1e-12);
    EXPECT_LE(x[2] + r, 0.05 + 1e-12);
    EXPECT_GE(2 * r, 2e-3);
    EXPECT_LE(2 * r, 3e-3);
    volume += 4.0 / 3.0 * M_PI * r * r * r;
    mass += 3900 * 4.0 / 3.0 * M_PI * r * r * r;
  }
  // The report sums the same masses in its own order: round-off of 1500 terms.
  EXPECT_NEAR(in.report.mass, mass, 1e-12 * mass);
  const double region = M_PI * (0.04 * 0.04 - 0.01 * 0.01) * 0.05;
  // The same volumes over the same region, summed in another order: round-off.
  EXPECT_NEAR(in.report.packing_fraction, volume / region, 1e-12);
}

TEST(Insertion, TargetMassIsMetToWithinHalfABeadPerComponent)
{
  // The paper's slurry-case mixture, scaled down: 50% 2–3 mm and 50% 3–4 mm by mass.
  const auto s = scene_from("mass", R"(
[particles]
material = "bead"
mass = 0.05
[particles.region]
lower = [-0.05, -0.05, 0.0]
upper = [0.05, 0.05, 0.1]
[particles.sizes.fine]
diameter_min = 2e-3
diameter_max = 3e-3
mass_fraction = 0.5
[particles.sizes.coarse]
diameter_min = 3e-3
diameter_max = 4e-3
mass_fraction = 0.5
)");
  const Insertion in = insert_particles(s);
  expect_no_overlap(in);
  expect_inside_box(in, {-0.05, -0.05, 0.0}, {0.05, 0.05, 0.1}, 2e-3, 4e-3);
  double fine = 0, coarse = 0;
  for (double r : in.particles.radius) (2 * r <= 3e-3 ? fine : coarse) += 3900 * 4.0 / 3.0 * M_PI * r * r * r;
  const double largest_bead = 3900 * M_PI / 6 * 4e-3 * 4e-3 * 4e-3;
  // Each component stops within half a bead of its share.
  EXPECT_NEAR(fine, 0.025, 0.5 * largest_bead);
  EXPECT_NEAR(coarse, 0.025, 0.5 * largest_bead);
  EXPECT_NEAR(in.report.mass, 0.05, largest_bead);
}

TEST(Insertion, CountSplitsAMixtureByMassFraction)
{
  // Equal mass in 1 mm and 2 mm beads: a 2 mm bead weighs 8 times as much,
  // so 8 of every 9 beads are 1 mm.
  const auto s = scene_from("count", R"(
[particles]
material = "bead"
count = 900
[particles.region]
lower = [-0.05, -0.05, 0.0]
upper = [0.05, 0.05, 0.1]
[particles.sizes.small]
diameter_min = 1e-3
diameter_max = 1e-3
mass_fraction = 0.5
[particles.sizes.large]
diameter_min = 2e-3
diameter_max = 2e-3
mass_fraction = 0.5
)");
  const Insertion in = insert_particles(s);
  expect_no_overlap(in);
  expect_inside_box(in, {-0.05, -0.05, 0.0}, {0.05, 0.05, 0.1}, 1e-3, 2e-3);
  int small = 0;
  for (double r : in.particles.radius) small += r < 0.75e-3;
  EXPECT_EQ(in.particles.radius.size(), 900u);
  EXPECT_EQ(small, 800);
}

TEST(Insertion, TruncatedGaussianDiametersHaveTheTruncatedMean)
{
  // Mean 2.2 mm, σ 0.4 mm truncated to [2, 3] mm: the truncated mean is
  // μ + σ·(φ(a) − φ(b))/(Φ(b) − Φ(a)) with a = −0.5, b = 2 (standard normal).
  const auto s = scene_from("gaussian", R"(
[particles]
material = "bead"
count = 20000
[particles.region]
lower = [-0.05, -0.05, 0.0]
upper = [0.05, 0.05, 0.1]
[particles.sizes.a]
distribution = "gaussian"
diameter_min = 2e-3
diameter_max = 3e-3
mean_diameter = 2.2e-3
std_diameter = 0.4e-3
)");
  const Insertion in = insert_particles(s);
  double sum = 0;
  for (double r : in.particles.radius) sum += 2 * r;
  const double mean = sum / in.particles.radius.size();
  const auto phi = [](double z) { return std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI); };
  const auto Phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  const double a = -0.5, b = 2.0, z = Phi(b) - Phi(a), shift = (phi(a) - phi(b)) / z;
  const double expected = 2.2e-3 + 0.4e-3 * shift;
  // 4 standard errors of the mean, σ_trunc/√n with the truncated normal's
  // σ_trunc² = σ²·[1 + (a·φ(a) − b·φ(b))/Z − ((φ(a) − φ(b))/Z)²] (0.25 mm).
  const double sigma = 0.4e-3 * std::sqrt(1 + (a * phi(a) - b * phi(b)) / z - shift * shift);
  EXPECT_NEAR(mean, expected, 4 * sigma / std::sqrt(static_cast<double>(in.particles.radius.size())));
}

TEST(Insertion, TheSameSeedGivesTheSameParticles)
{
  const std::string block = "[particles]\nmaterial = \"bead\"\ncount = 500\nvelocity_spread = 0.1\n"
                            "[particles.region]\nlower = [-0.05, -0.05, 0.0]\nupper = [0.05, 0.05, 0.1]\n"
                            "[particles.sizes.a]\ndiameter_min = 2e-3\ndiameter_max = 3e-3\n";
  const Insertion a = insert_particles(scene_from("seed_a", block)), b = insert_particles(scene_from("seed_b", block));
  EXPECT_EQ(a.particles.position, b.particles.position);
  EXPECT_EQ(a.particles.radius, b.particles.radius);
  EXPECT_EQ(a.particles.velocity, b.particles.velocity);
}

}  // namespace
}  // namespace millsim::dem
