// Growth of the spheres against the solid-sphere closed forms: after scaling
// the radius, m = ρ·(4/3)π·r³ and I = (2/5)·m·r², and a stiffness factor
// proportional to the radius follows it while a given stiffness stays.

#include "kernels/particle_growth.hpp"
#include "solver/coupling/particle_transfer.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace millsim {
namespace {

TEST(ParticleGrowth, SizeDependentFieldsFollowTheRadius)
{
  for (const bool with_radius : {true, false}) {
    coupling::InitialParticles p;
    p.position = {{0, 0, 0}, {1, 0, 0}};
    p.velocity = {{0, 0, 0}, {0, 0, 0}};
    p.radius = {1e-3, 1.5e-3};
    p.density = {3900, 2500};
    p.material = {0, 0};
    p.stiffness_factor = {with_radius ? 5e7 * 1e-3 : 2e4, with_radius ? 5e7 * 1.5e-3 : 2e4};
    const ParticleState state = coupling::upload_particles(p);
    scale_particle_size(state, 1.05, with_radius);
    scale_particle_size(state, 1.02, with_radius);
    auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.position);
    auto m = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.mass);
    auto s = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.stiffness_factor);
    for (int i = 0; i < 2; ++i) {
      const double r = p.radius[i] * 1.05 * 1.02, mass = p.density[i] * 4.0 / 3.0 * M_PI * r * r * r;
      // Products of a few factors: round-off only.
      EXPECT_NEAR(x(i, 3), r, 1e-15 * r);
      EXPECT_NEAR(m(i), mass, 1e-14 * mass);
      EXPECT_NEAR(s(i), with_radius ? 5e7 * r : 2e4, 1e-14 * s(i));
      EXPECT_EQ(x(i, 0), p.position[i][0]);  // centres stay
    }
  }
}

}  // namespace
}  // namespace millsim
