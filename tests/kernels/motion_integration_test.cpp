// Velocity Verlet against the closed form of motion under a constant force:
// x(t) = x0 + v0·t + ½·a·t², v(t) = v0 + a·t, ω(t) = ω0 + (T/I)·t.
// The scheme is exact for constant acceleration (its error term involves the
// third derivative of x), so only round-off separates the two.

#include "kernels/motion_integration.hpp"
#include "solver/coupling/particle_transfer.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace millsim {
namespace {

coupling::InitialParticles spread_of_particles(int n)
{
  coupling::InitialParticles p;
  for (int i = 0; i < n; ++i) {
    p.position.push_back({0.01 * i, -0.02 * i, 0.5});
    p.velocity.push_back({0.3 - 0.01 * i, 0.2, 1.5 + 0.05 * i});
    p.radius.push_back(1e-3 * (1 + i % 3));
    p.material.push_back(0);
  }
  p.solids = {SolidMaterial{3900, 0, 0}};
  return p;
}

// Round-off bound: a step changes x and v by a few roundings of the
// magnitudes in play (eps = 2.2e-16 relative); 8 roundings per step, summed
// over n steps without cancellation, bounds the accumulated error.
double round_off_bound(long long steps, double magnitude) { return 8.0 * steps * 2.2e-16 * std::max(1.0, magnitude); }

TEST(MotionIntegration, BallisticFlightMatchesClosedForm)
{
  const auto initial = spread_of_particles(37);
  ParticleState state = coupling::upload_particles(initial);
  const Vector3 g{0.4, -1.0, -9.81};
  const double dt = 1e-4;
  const long long steps = 2000;
  for (long long s = 0; s < steps; ++s) {
    half_kick(state, g, dt);
    drift(state, dt);
    clear_forces(state);
    half_kick(state, g, dt);
  }
  const double t = steps * dt;
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.position);
  auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.velocity);
  for (std::size_t i = 0; i < initial.radius.size(); ++i) {
    for (int d = 0; d < 3; ++d) {
      const double x_exact = initial.position[i][d] + initial.velocity[i][d] * t + 0.5 * g[d] * t * t;
      const double v_exact = initial.velocity[i][d] + g[d] * t;
      EXPECT_NEAR(x(i, d), x_exact, round_off_bound(steps, std::abs(x_exact))) << "particle " << i << " axis " << d;
      EXPECT_NEAR(v(i, d), v_exact, round_off_bound(steps, std::abs(v_exact))) << "particle " << i << " axis " << d;
    }
  }
}

// Every particle's force and torque set (a free function: a CUDA extended
// lambda cannot be defined in a TEST body, a private member function).
void set_loads(const ParticleState& state, const Vector3& force, const Vector3& torque)
{
  const auto f = state.force, t = state.torque;
  const Real f_load[3] = {force[0], force[1], force[2]}, t_load[3] = {torque[0], torque[1], torque[2]};  // std::array is host code
  Kokkos::parallel_for(
      "test::set_loads", range(state.size()), KOKKOS_LAMBDA(const int i) {
        for (int d = 0; d < 3; ++d) {
          f(i, d) = f_load[d];
          t(i, d) = t_load[d];
        }
      });
}

TEST(MotionIntegration, ConstantForceAndTorqueMatchClosedForm)
{
  const auto initial = spread_of_particles(5);
  ParticleState state = coupling::upload_particles(initial);
  const Vector3 no_gravity{0, 0, 0};
  const Vector3 force{1e-3, 0, -2e-3};  // N
  const Vector3 torque{0, 1e-9, 3e-9};  // N·m
  set_loads(state, force, torque);
  const double dt = 2e-5;
  const long long steps = 500;
  for (long long s = 0; s < steps; ++s) {
    half_kick(state, no_gravity, dt);
    drift(state, dt);
    half_kick(state, no_gravity, dt);  // loads unchanged: constant force
  }
  const double t = steps * dt;
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.position);
  auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.angular_velocity);
  for (std::size_t i = 0; i < state.size(); ++i) {
    // Inertia of a solid sphere, 2/5·m·r², independent of the code's formula.
    const double r = initial.radius[i];
    const double m = 3900 * 4.0 / 3.0 * M_PI * r * r * r;
    // The mass the kernels form from density and radius (a few roundings).
    EXPECT_NEAR(initial.solids[0].mass(r), m, 1e-15 * m);
    for (int d = 0; d < 3; ++d) {
      const double x_exact = initial.position[i][d] + initial.velocity[i][d] * t + 0.5 * force[d] / m * t * t;
      EXPECT_NEAR(x(i, d), x_exact, round_off_bound(steps, std::abs(x_exact)));
      const double w_exact = torque[d] / (0.4 * m * r * r) * t;
      EXPECT_NEAR(w(i, d), w_exact, round_off_bound(steps, std::abs(w_exact)));
    }
  }
}

// Two copies of the same 50 particles, each with a force along x and a
// torque about z growing with the index (particle i gets (i + 1)·1e-4 N and
// (i + 1)·1e-9 N·m).
std::array<ParticleState, 2> two_loaded_copies()
{
  const auto initial = spread_of_particles(50);
  std::array<ParticleState, 2> copies{coupling::upload_particles(initial), coupling::upload_particles(initial)};
  for (const ParticleState& s : copies) {
    const auto force = s.force;
    const auto torque = s.torque;
    Kokkos::parallel_for(
        "test::loads", range(s.size()), KOKKOS_LAMBDA(const int i) {
          force(i, 0) = 1e-4 * (i + 1);
          torque(i, 2) = 1e-9 * (i + 1);
        });
  }
  return copies;
}

// The first three columns of two particle fields the same to the bit.
template <class Field>
void expect_same_bits(const Field& a, const Field& b)
{
  auto ha = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), a);
  auto hb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), b);
  for (std::size_t i = 0; i < ha.extent(0); ++i)
    for (int d = 0; d < 3; ++d) EXPECT_EQ(ha(i, d), hb(i, d)) << "particle " << i << ", component " << d;
}

TEST(MotionIntegration, FusedKickAndDriftEqualsKickThenDriftBitwise)
{
  auto [a, b] = two_loaded_copies();
  const Vector3 g{0.4, -1.0, -9.81};
  for (int k = 0; k < 100; ++k) {
    half_kick(a, g, 1e-4);
    drift(a, 1e-4);
    kick_and_drift(b, g, 1e-4);
  }
  expect_same_bits(a.position, b.position);
  expect_same_bits(a.angular_velocity, b.angular_velocity);
}

// The power correction the kicks sum while they apply the forces, and the
// one summed apart, against Σ |F|²/m + F·g + |T|²/I written out here with
// m = ρ·4/3·π·r³ and I = 2/5·m·r²: within 1e-13 relative (50 terms of a few
// roundings each, the mass and inertia formed in another order), and the
// kick itself unchanged by the summing (bitwise, against a kick without it).
TEST(MotionIntegration, KicksSumTheHalfStepPowerCorrectionOfTheirForces)
{
  auto [summed, plain] = two_loaded_copies();
  const Vector3 g{0.4, -1.0, -9.81};
  const auto initial = spread_of_particles(50);
  double expected = 0;
  for (int i = 0; i < 50; ++i) {
    const double r = initial.radius[i], m = 3900 * 4.0 / 3.0 * M_PI * r * r * r, inertia = 0.4 * m * r * r;
    const double f = 1e-4 * (i + 1), t = 1e-9 * (i + 1);  // two_loaded_copies: F along x, T about z
    expected += f * f / m + f * g[0] + t * t / inertia;
  }
  const Real apart = half_step_power_correction(summed, g);
  Real by_kick = 0, by_half_kick = 0;
  kick_and_drift(summed, g, 1e-4, true, &by_kick);
  kick_and_drift(plain, g, 1e-4, true);
  half_kick(summed, g, 1e-4, &by_half_kick);
  half_kick(plain, g, 1e-4);
  for (const Real sum : {apart, by_kick, by_half_kick}) EXPECT_NEAR(sum, expected, 1e-13 * std::abs(expected));
  expect_same_bits(summed.velocity, plain.velocity);
  expect_same_bits(summed.position, plain.position);
}

TEST(MotionIntegration, DeferredHalfKickIsTheSameVelocityVerletStep)
{
  // Velocity Verlet's closing half kick of one step and the opening one of
  // the next use the same forces, so applying both at once (the leapfrog
  // form) is the same scheme: after 100 steps with the closing kicks
  // deferred, and one last half kick to bring the velocities to the full
  // step, the state agrees with the plain kick-drift-kick one to round-off
  // (1e-12 relative: 100 steps of sums whose terms differ in their last
  // bits), and differs by the half kick without that last one.
  auto [plain, deferred] = two_loaded_copies();
  const Vector3 g{0.4, -1.0, -9.81};
  const Real dt = 1e-4;
  for (int k = 0; k < 100; ++k) {
    kick_and_drift(plain, g, dt);
    half_kick(plain, g, dt);
    kick_and_drift(deferred, g, dt, k > 0);
  }
  // Copies (create_mirror allocates even on a host backend, where a mirror
  // view would be the state itself).
  auto x_behind = Kokkos::create_mirror(deferred.position);
  auto v_behind = Kokkos::create_mirror(deferred.velocity);
  Kokkos::deep_copy(x_behind, deferred.position);
  Kokkos::deep_copy(v_behind, deferred.velocity);
  half_kick(deferred, g, dt);
  auto xa = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), plain.position);
  auto va = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), plain.velocity);
  auto wa = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), plain.angular_velocity);
  auto vb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), deferred.velocity);
  auto wb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), deferred.angular_velocity);
  // The two schemes add the same terms in another grouping: round-off of
  // 100 steps, far below 1e-12 of the value (+1e-3 of a unit where it is 0).
  for (std::size_t i = 0; i < plain.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(x_behind(i, d), xa(i, d), 1e-12 * (std::abs(xa(i, d)) + 1e-3));
      EXPECT_NEAR(vb(i, d), va(i, d), 1e-12 * (std::abs(va(i, d)) + 1e-3));
      EXPECT_NEAR(wb(i, d), wa(i, d), 1e-12 * (std::abs(wa(i, d)) + 1e-3));
    }
  // Before the last half kick the velocity is half a step of gravity behind
  // (particle 0 has no load along z). The two v_z (about 1.4 m/s) carry
  // the round-off of 100 steps, two roundings a step in the plain scheme
  // and one in the deferred (half an ulp each, 1.1e-16 m/s): at most 3e-14
  // m/s together; 1e-12 m/s is a margin over that, 2e-9 of the 4.9e-4 m/s
  // half kick it checks.
  EXPECT_NEAR(va(0, 2) - v_behind(0, 2), 0.5 * dt * g[2], 1e-12);
}

}  // namespace
}  // namespace millsim
