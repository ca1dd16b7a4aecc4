#pragma once
// Grinding-media state as structure of arrays: one Kokkos View per field, so
// a kernel touches only the fields it needs and loads coalesce on a GPU.

#include "types.hpp"

#include <string>

namespace millsim {

struct ParticleState {
  // m: x, y, z, and in column 3 the radius, so that the contact kernels
  // gather a partner's position and radius in one 32-byte load.
  View<Real* [4]> position;
  View<Real* [3]> velocity;          // m/s
  View<Real* [3]> angular_velocity;  // rad/s
  View<Real* [3]> force;             // N, sum of contact and fluid forces this step
  View<Real* [3]> torque;            // N·m, about the particle centre
  View<Real*> mass;                  // kg (the moment of inertia is sphere_inertia(mass, radius))
  View<Real*> stiffness_factor;      // N/m, s_i: a pair's normal stiffness is s_i·s_j/(s_i + s_j)
  View<int*> material;               // index into the scene's material list
  View<int*> id;                     // stable identifier, survives reordering

  ParticleState() = default;
  explicit ParticleState(std::size_t count)
      : position("millsim::position", count),
        velocity("millsim::velocity", count),
        angular_velocity("millsim::angular_velocity", count),
        force("millsim::force", count),
        torque("millsim::torque", count),
        mass("millsim::mass", count),
        stiffness_factor("millsim::stiffness_factor", count),
        material("millsim::material", count),
        id("millsim::id", count)
  {
  }

  std::size_t size() const { return position.extent(0); }
};

// Moment of inertia of a solid sphere, I = 2/5·m·r² (kg·m²). Formed where it
// is needed instead of stored: 8 bytes less per particle, and one load less
// per contact partner.
KOKKOS_INLINE_FUNCTION Real sphere_inertia(Real mass, Real radius) { return Real(0.4) * mass * radius * radius; }

}  // namespace millsim
