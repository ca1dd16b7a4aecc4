#include "motion_integration.hpp"

namespace millsim {

void half_kick(const ParticleState& state, const Vector3& gravity, Real time_step)
{
  const Real half_dt = Real(0.5) * time_step;
  const Real gx = gravity[0], gy = gravity[1], gz = gravity[2];
  const auto velocity = state.velocity;
  const auto angular_velocity = state.angular_velocity;
  const auto force = state.force;
  const auto torque = state.torque;
  const auto mass = state.mass;
  const auto inertia = state.inertia;
  Kokkos::parallel_for(
      "millsim::half_kick", range(state.size()), KOKKOS_LAMBDA(const int i) {
        const Real inv_mass = Real(1) / mass(i);
        const Real inv_inertia = Real(1) / inertia(i);
        velocity(i, 0) += half_dt * (force(i, 0) * inv_mass + gx);
        velocity(i, 1) += half_dt * (force(i, 1) * inv_mass + gy);
        velocity(i, 2) += half_dt * (force(i, 2) * inv_mass + gz);
        // Spheres: the inertia tensor is isotropic, so Euler's equations reduce
        // to dω/dt = T/I with no gyroscopic term.
        for (int d = 0; d < 3; ++d) angular_velocity(i, d) += half_dt * torque(i, d) * inv_inertia;
      });
}

void kick_and_drift(const ParticleState& state, const Vector3& gravity, Real time_step)
{
  const Real dt = time_step, half_dt = Real(0.5) * time_step;
  const Real gx = gravity[0], gy = gravity[1], gz = gravity[2];
  const auto position = state.position;
  const auto velocity = state.velocity;
  const auto angular_velocity = state.angular_velocity;
  const auto force = state.force;
  const auto torque = state.torque;
  const auto mass = state.mass;
  const auto inertia = state.inertia;
  Kokkos::parallel_for(
      "millsim::kick_and_drift", range(state.size()), KOKKOS_LAMBDA(const int i) {
        const Real inv_mass = Real(1) / mass(i);
        const Real inv_inertia = Real(1) / inertia(i);
        const Real g[3] = {gx, gy, gz};
        for (int d = 0; d < 3; ++d) {
          // The same operations as half_kick followed by drift, so the two
          // paths give the same bits.
          velocity(i, d) += half_dt * (force(i, d) * inv_mass + g[d]);
          position(i, d) += dt * velocity(i, d);
          angular_velocity(i, d) += half_dt * torque(i, d) * inv_inertia;
        }
      });
}

void drift(const ParticleState& state, Real time_step)
{
  const auto position = state.position;
  const auto velocity = state.velocity;
  Kokkos::parallel_for(
      "millsim::drift", range(state.size()), KOKKOS_LAMBDA(const int i) {
        for (int d = 0; d < 3; ++d) position(i, d) += time_step * velocity(i, d);
      });
}

void clear_forces(const ParticleState& state)
{
  Kokkos::deep_copy(state.force, Real(0));
  Kokkos::deep_copy(state.torque, Real(0));
}

}  // namespace millsim
