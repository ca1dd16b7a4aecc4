// Whole-system reductions against sums done by hand on the host.

#include "kernels/state_diagnostics.hpp"
#include "solver/coupling/particle_transfer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace millsim {
namespace {

coupling::InitialParticles two_particles()
{
  coupling::InitialParticles p;
  p.position = {{0, 0, 1}, {1, 2, -0.5}};
  p.velocity = {{3, 0, -4}, {0, 1, 0}};
  p.radius = {0.01, 0.02};
  p.material = {0, 1};
  p.solids = {SolidMaterial{1000, 0, 0}, SolidMaterial{2000, 0, 0}};
  return p;
}

TEST(StateDiagnostics, EnergiesAndMomentumEqualHandSums)
{
  const auto p = two_particles();
  const ParticleState state = coupling::upload_particles(p);
  const Vector3 g{0, 0, -9.81};
  const ParticleTotals totals = particle_totals(state, g);
  const double m0 = 1000 * 4.0 / 3.0 * M_PI * 1e-6, m1 = 2000 * 4.0 / 3.0 * M_PI * 8e-6;
  // |v0| = 5 m/s, |v1| = 1 m/s; potential m·g·z with z the height.
  // Relative 1e-14: a handful of roundings in sums of two terms.
  EXPECT_NEAR(totals.translational_kinetic_energy, 0.5 * m0 * 25 + 0.5 * m1 * 1, 1e-14 * m0 * 25);
  EXPECT_NEAR(totals.potential_energy, 9.81 * (m0 * 1 + m1 * -0.5), 1e-14 * 9.81 * m1);
  EXPECT_NEAR(totals.momentum[0], m0 * 3, 1e-14 * m0 * 3);
  EXPECT_NEAR(totals.momentum[1], m1 * 1, 1e-14 * m1);
  EXPECT_NEAR(totals.momentum[2], m0 * -4, 1e-14 * m0 * 4);
  EXPECT_DOUBLE_EQ(totals.max_speed, 5.0);
  EXPECT_EQ(totals.rotational_kinetic_energy, 0.0);
}

TEST(StateDiagnostics, AllFiniteStateHasNoBadParticle)
{
  EXPECT_EQ(first_non_finite_particle(coupling::upload_particles(two_particles())), -1);
}

TEST(StateDiagnostics, FindsTheLowestIndexWithANonFiniteValue)
{
  auto p = two_particles();
  for (int i = 0; i < 50; ++i) {
    p.position.push_back({0, 0, 0});
    p.velocity.push_back({0, 0, 0});
    p.radius.push_back(0.01);
    p.material.push_back(0);
  }
  p.velocity[40][1] = std::numeric_limits<double>::quiet_NaN();
  p.position[17][2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(first_non_finite_particle(coupling::upload_particles(p)), 17);
}

}  // namespace
}  // namespace millsim
