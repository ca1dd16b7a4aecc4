// Sliding and rolling friction of a sphere on a plane against the closed
// forms of VALIDATION.md §1.

#include "impact.hpp"

#include <gtest/gtest.h>

namespace millsim::testing {
namespace {

constexpr double g = 9.81;

struct OnTheFloor {
  double radius = 1e-3, density = 3900, stiffness = 1e5;
  double mass() const { return sphere_mass(radius, density); }
  // Resting at its equilibrium overlap m·g/k, so the normal force is m·g
  // from the start and there is no bounce.
  DemHarness make(const MaterialPair& pair, Vec3 v, Vec3 w) const
  {
    auto p = spheres({{0, 0, radius - mass() * g / stiffness}}, {v}, radius, density);
    DemHarness h(p, stiffness, pair, {plane_wall({0, 0, 0}, {0, 0, 1}, stiffness)});
    set_spin(h, w);
    return h;
  }
  static void set_spin(DemHarness& h, Vec3 w)
  {
    auto spin = h.state().angular_velocity;
    Kokkos::parallel_for(
        "test::spin", range(1), KOKKOS_LAMBDA(const int) {
          spin(0, 0) = w.x;
          spin(0, 1) = w.y;
          spin(0, 2) = w.z;
        });
  }
  double contact_time() const { return M_PI * std::sqrt(mass() / stiffness); }
};

TEST(Friction, SlidingSphereRollsAtFiveSeventhsOfItsSpeed)
{
  // Launched at v0 without spin: slides until v = 5/7·v0 at t = 2·v0/(7·μ·g),
  // having travelled 12·v0²/(49·μ·g).
  const OnTheFloor floor;
  const double v0 = 0.5, mu = 0.3;
  DemHarness h = floor.make({0.5, 2.0 / 7.0, 0.0, mu, 0.0}, {v0, 0, 0}, {0, 0, 0});
  const double dt = floor.contact_time() / 50;
  const double t_roll = 2 * v0 / (7 * mu * g), s_roll = 12 * v0 * v0 / (49 * mu * g);
  double t = 0, slip_prev = v0, t_found = -1, x_found = 0;
  const Vector3 gravity{0, 0, -g};
  while (t < 2 * t_roll) {
    const double x_prev = h.positions()[0].x;
    h.step(dt, gravity);
    t += dt;
    const double slip = h.velocities()[0].x - floor.radius * h.angular_velocities()[0].y;
    if (t_found < 0 && slip <= 0.0) {
      // Interpolate the zero of the slip velocity within the step.
      const double f = slip_prev / (slip_prev - slip);
      t_found = t - dt + f * dt;
      x_found = x_prev + f * (h.positions()[0].x - x_prev);
    }
    slip_prev = slip;
  }
  ASSERT_GT(t_found, 0) << "the sphere never started rolling";
  // 1%: the transition is resolved to a step (1/50 of a contact time, 0.01%
  // of t_roll); what remains is the tangential spring's compliance as it
  // takes up the stick.
  EXPECT_NEAR(t_found, t_roll, 0.01 * t_roll);
  EXPECT_NEAR(x_found, s_roll, 0.01 * s_roll);
  // Rolling, the speed is 5/7·v0 whenever the transition came; what
  // remains is the undamped tangential spring's stick oscillation, of
  // amplitude μ·g/ω_t ≈ 4e-5 m/s (0.01% of v0): 0.5% of v0 is far above it.
  EXPECT_NEAR(h.velocities()[0].x, 5.0 / 7.0 * v0, 0.005 * v0);
}

TEST(Friction, RollingResistanceStopsASphereAtTheClosedFormDistance)
{
  // Rolling at v0 (ω0 = v0/R) with constant-torque resistance μ_r·R·F_n:
  // decelerates at 5/7·μ_r·g, stops after 7·v0/(5·μ_r·g) at 7·v0²/(10·μ_r·g).
  const OnTheFloor floor;
  const double v0 = 0.05, mu_r = 0.05;
  DemHarness h = floor.make({0.5, 2.0 / 7.0, 0.0, 0.5, mu_r}, {v0, 0, 0}, {0, v0 / floor.radius, 0});
  const double dt = floor.contact_time() / 50;
  const double t_stop = 7 * v0 / (5 * mu_r * g), s_stop = 7 * v0 * v0 / (10 * mu_r * g);
  const Vector3 gravity{0, 0, -g};
  double t = 0, t_found = -1, x_found = 0, v_half = 0;
  while (t < 1.5 * t_stop) {
    h.step(dt, gravity);
    t += dt;
    const double v = h.velocities()[0].x;
    if (v_half == 0 && t >= 0.5 * t_stop) v_half = v;
    // Stopped: from 1e-3·v0 the deceleration 5/7·μ_r·g takes 0.1% of t_stop to zero.
    if (t_found < 0 && v <= 1e-3 * v0) {
      t_found = t;
      x_found = h.positions()[0].x;
    }
  }
  ASSERT_GT(t_found, 0) << "the sphere never stopped";
  // 2%: the torque is limited near ω = 0 so it cannot reverse the rotation in
  // one step; the last 0.1% of the speed is lost over a few steps.
  EXPECT_NEAR(t_found, t_stop, 0.02 * t_stop);
  EXPECT_NEAR(x_found, s_stop, 0.02 * s_stop);
  // Sampled at the first step past t_stop/2 (a step is 3e-6 of t_stop): a
  // deceleration 2% off (the bound above) puts the speed 1% of v0 off there.
  EXPECT_NEAR(v_half, 0.5 * v0, 0.01 * v0) << "uniform deceleration: half the speed at half the time";
  // The limiter leaves at most one step's deceleration, 5/7·μ_r·g·Δt = 3e-7
  // m/s (6e-6 of v0), below the stop threshold.
  EXPECT_LT(std::abs(h.velocities()[0].x), 1e-3 * v0) << "it stays stopped";
}

}  // namespace
}  // namespace millsim::testing
