#include "motion_integration.hpp"

namespace millsim {

namespace {

// v += ½Δt·(F/m + g), ω += ½Δt·T/I for one particle. Spheres: the inertia
// tensor is isotropic, so Euler's equations reduce to dω/dt = T/I with no
// gyroscopic term.
struct HalfKick {
  View<Real* [3]> velocity, angular_velocity, force, torque;
  View<Real*> mass, inertia;
  Real half_dt;
  Real g[3];

  HalfKick(const ParticleState& state, const Vector3& gravity, Real time_step)
      : velocity(state.velocity),
        angular_velocity(state.angular_velocity),
        force(state.force),
        torque(state.torque),
        mass(state.mass),
        inertia(state.inertia),
        half_dt(Real(0.5) * time_step),
        g{gravity[0], gravity[1], gravity[2]}
  {
  }

  KOKKOS_INLINE_FUNCTION void operator()(const int i) const
  {
    const Real inv_mass = Real(1) / mass(i);
    const Real inv_inertia = Real(1) / inertia(i);
    for (int d = 0; d < 3; ++d) {
      velocity(i, d) += half_dt * (force(i, d) * inv_mass + g[d]);
      angular_velocity(i, d) += half_dt * torque(i, d) * inv_inertia;
    }
  }
};

}  // namespace

void half_kick(const ParticleState& state, const Vector3& gravity, Real time_step)
{
  Kokkos::parallel_for("millsim::half_kick", range(state.size()), HalfKick(state, gravity, time_step));
}

void kick_and_drift(const ParticleState& state, const Vector3& gravity, Real time_step)
{
  // The same operations as half_kick followed by drift, so the two paths give
  // the same bits.
  const HalfKick kick(state, gravity, time_step);
  const auto position = state.position;
  const auto velocity = state.velocity;
  Kokkos::parallel_for(
      "millsim::kick_and_drift", range(state.size()), KOKKOS_LAMBDA(const int i) {
        kick(i);
        for (int d = 0; d < 3; ++d) position(i, d) += time_step * velocity(i, d);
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
