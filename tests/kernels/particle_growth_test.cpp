// Growth of the spheres against the solid-sphere closed forms: after scaling
// the radius, m = ρ·(4/3)π·r³, and a stiffness factor proportional to the
// radius follows it while a given stiffness stays.

#include "kernels/particle_growth.hpp"
#include "solver/coupling/particle_transfer.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace millsim {
namespace {

// Each particle's mass and stiffness factor as the kernels form them (a free
// function: a device lambda may not sit in a test body).
// Mass, stiffness factor and moment of inertia, as the kernels form them.
View<Real* [3]> mass_and_stiffness(const ParticleState& state)
{
  const ParticleMass mass_of(state);
  const auto x = state.position;
  const auto material = state.material;
  const auto solids = state.solids;
  View<Real* [3]> formed("test::mass_and_stiffness", state.size());
  Kokkos::parallel_for(
      "test::mass_and_stiffness", range(state.size()), KOKKOS_LAMBDA(const int i) {
        formed(i, 0) = mass_of(i);
        formed(i, 1) = solids(material(i)).stiffness_factor(x(i, 3));
        formed(i, 2) = sphere_inertia(mass_of(i), x(i, 3));
      });
  return formed;
}

TEST(ParticleGrowth, SizeDependentFieldsFollowTheRadius)
{
  for (const bool with_radius : {true, false}) {
    coupling::InitialParticles p;
    p.position = {{0, 0, 0}, {1, 0, 0}};
    p.velocity = {{0, 0, 0}, {0, 0, 0}};
    p.radius = {1e-3, 1.5e-3};
    p.material = {0, 1};
    const double density[2] = {3900, 2500};
    for (const double rho : density) p.solids.push_back(with_radius ? SolidMaterial{rho, 5e7, 0} : SolidMaterial{rho, 0, 2e4});
    const ParticleState state = coupling::upload_particles(p);
    scale_particle_size(state, 1.05);
    scale_particle_size(state, 1.02);
    auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.position);
    auto f = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), mass_and_stiffness(state));
    for (int i = 0; i < 2; ++i) {
      const double r = p.radius[i] * 1.05 * 1.02, mass = density[i] * 4.0 / 3.0 * M_PI * r * r * r;
      // Products of a few factors: round-off only.
      EXPECT_NEAR(x(i, 3), r, 1e-15 * r);
      EXPECT_NEAR(f(i, 0), mass, 1e-14 * mass);
      EXPECT_NEAR(f(i, 1), with_radius ? 5e7 * r : 2e4, 1e-14 * f(i, 1));
      EXPECT_NEAR(f(i, 2), 0.4 * mass * r * r, 1e-14 * f(i, 2));  // I = (2/5)·m·r² of a solid sphere
      EXPECT_EQ(x(i, 0), p.position[i][0]);  // centres stay
    }
  }
}

}  // namespace
}  // namespace millsim
