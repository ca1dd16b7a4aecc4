// Conservation laws of the discrete system (VALIDATION.md §1 conditions):
// with no damping and no friction the total energy of a dense, compressed
// packing stays constant; with damping and friction but no walls, the linear
// momentum stays constant to round-off (every contact force has an exactly
// opposite partner).

#include "dem_harness.hpp"

#include <gtest/gtest.h>

#include <random>

namespace millsim::testing {
namespace {

constexpr double radius = 1e-3, density = 3900, stiffness = 1e5;

// 4×4×4 FCC cells (256 spheres) with nearest neighbours 2% closer than a
// diameter: every sphere starts compressed against its 12 neighbours, and
// moves with a random velocity of up to 0.05 m/s per component.
coupling::InitialParticles compressed_packing(unsigned seed)
{
  const double a = std::sqrt(2.0) * 2 * radius * 0.98;
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  std::vector<Vec3> x, v;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        for (const auto& b : basis) {
          x.push_back({(i + b[0]) * a, (j + b[1]) * a, (k + b[2]) * a});
          v.push_back({u(random), u(random), u(random)});
        }
  return spheres(x, v, radius, density);
}

// Kinetic plus elastic energy Σ½m v² + Σ½I ω² + Σ_pairs ½k δ² (+ walls),
// summed on the host from the positions: independent of the force kernels.
double total_energy(DemHarness& h, const std::vector<AnalyticWall>& walls)
{
  const auto x = h.positions(), v = h.velocities(), w = h.angular_velocities();
  const double m = density * 4.0 / 3.0 * M_PI * radius * radius * radius, I = 0.4 * m * radius * radius;
  double energy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    energy += 0.5 * m * dot(v[i], v[i]) + 0.5 * I * dot(w[i], w[i]);
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      const double overlap = 2 * radius - norm(x[i] - x[j]);
      if (overlap > 0) energy += 0.5 * stiffness * overlap * overlap;
    }
    for (const auto& wall : walls) {
      const double overlap = radius - dot(x[i] - wall.point, wall.direction);
      if (overlap > 0) energy += 0.5 * stiffness * overlap * overlap;
    }
  }
  return energy;
}

TEST(Conservation, EnergyOfAnUndampedFrictionlessPackingDriftsLessThan1e4)
{
  const auto p = compressed_packing(7);
  // A box of plane walls around the packing, touching its outer spheres.
  const double a = std::sqrt(2.0) * 2 * radius * 0.98, far = 3.5 * a + radius;
  const std::vector<AnalyticWall> walls = {plane_wall({-radius, 0, 0}, {1, 0, 0}, stiffness), plane_wall({far, 0, 0}, {-1, 0, 0}, stiffness),
                                           plane_wall({0, -radius, 0}, {0, 1, 0}, stiffness), plane_wall({0, far, 0}, {0, -1, 0}, stiffness),
                                           plane_wall({0, 0, -radius}, {0, 0, 1}, stiffness), plane_wall({0, 0, far}, {0, 0, -1}, stiffness)};
  DemHarness h(p, stiffness, frictionless(0.0), walls);
  const double m = density * 4.0 / 3.0 * M_PI * radius * radius * radius;
  // Each sphere is held by up to 12 springs: ω_max ≈ √(12·k/m); ω·dt ≈ 0.02
  // keeps velocity Verlet's bounded energy error, ~(ω·dt)²/8 of the elastic
  // energy, near 5e-5.
  const double dt = 0.02 / std::sqrt(12 * stiffness / m);
  const double e0 = total_energy(h, walls);
  double worst = 0;
  for (int s = 1; s <= 10000; ++s) {
    h.step(dt);
    if (s % 1000 == 0) worst = std::max(worst, std::abs(total_energy(h, walls) - e0) / e0);
  }
  EXPECT_LT(worst, 1e-4) << "relative energy change over 1e4 steps";
  // The start has 1176 touching pairs (the nearest neighbours of the finite
  // 4×4×4 FCC block: 12 for an inner sphere, 9.2 on average with the surface
  // ones), held compressed by the walls at the outer spheres; 700 (60% of
  // them) only says the packing did not come apart, a margin under it.
  EXPECT_GT(h.last_pairs().touching_pairs, 700) << "the packing stays dense (12 contacts per inner sphere, 9.2 on average)";
}

TEST(Conservation, LinearMomentumOfAWallFreeSystemIsConservedToRoundOff)
{
  const auto p = compressed_packing(11);
  DemHarness h(p, stiffness, {0.5, 2.0 / 7.0, 0.1, 0.3, 0.01}, {});
  const double m = density * 4.0 / 3.0 * M_PI * radius * radius * radius;
  const auto momentum = [&] {
    Vec3 sum{0, 0, 0};
    double scale = 0;
    for (const auto& v : h.velocities()) {
      sum = sum + m * v;
      scale += m * norm(v);
    }
    return std::make_pair(sum, scale);
  };
  const auto [p0, scale] = momentum();
  const double dt = 0.05 / std::sqrt(12 * stiffness / m);
  for (int s = 0; s < 5000; ++s) h.step(dt);
  const auto [p1, unused] = momentum();
  (void)unused;
  // A pair's force is evaluated once and added to one particle and
  // subtracted from the other (Newton's third law in the kernel), so the
  // pair's ±f cancel exactly; the per-particle sums only reorder the
  // additions: round-off, ~1e-16 per step of the momentum scale.
  EXPECT_LT(norm(p1 - p0), 1e-12 * scale);
}

}  // namespace
}  // namespace millsim::testing
