#pragma once
// Grinding-media state as structure of arrays: one Kokkos View per field, so
// a kernel touches only the fields it needs and loads coalesce on a GPU.

#include "types.hpp"

#include <string>

namespace millsim {

// What a particle's mass and normal stiffness factor follow from, per
// material: m = ρ·4/3·π·r³ (solid spheres) and s = stiffness_per_radius·r +
// stiffness_constant (one of the two is 0: s = κ·K·r from the bulk modulus,
// or a stiffness given directly, s = 2·k_n). Formed from the radius where
// they are used instead of stored: 16 bytes less per particle, and they
// follow the radius when the particles grow.
struct SolidMaterial {
  Real density = 0;               // kg/m³
  Real stiffness_per_radius = 0;  // N/m²
  Real stiffness_constant = 0;    // N/m

  KOKKOS_INLINE_FUNCTION Real mass(Real radius) const
  {
    return density * Real(4.18879020478639098) * radius * radius * radius;  // 4/3·π
  }
  KOKKOS_INLINE_FUNCTION Real stiffness_factor(Real radius) const { return stiffness_per_radius * radius + stiffness_constant; }
};

struct ParticleState {
  // m: x, y, z, and in column 3 the radius, so that the contact kernels
  // gather a partner's position and radius in one 32-byte load.
  View<Real* [4]> position;
  View<Real* [3]> velocity;          // m/s
  View<Real* [3]> angular_velocity;  // rad/s
  View<Real* [3]> force;             // N, sum of contact and fluid forces this step
  View<Real* [3]> torque;            // N·m, about the particle centre
  View<int*> material;               // index into the scene's material list
  View<int*> id;                     // stable identifier, survives reordering
  // [material]: a particle's mass is solids(material(i)).mass(r_i), its
  // stiffness factor s_i likewise (a pair's normal stiffness is
  // s_i·s_j/(s_i + s_j)); the moment of inertia is sphere_inertia(m, r).
  View<SolidMaterial*> solids;

  ParticleState() = default;
  ParticleState(std::size_t count, std::size_t material_count)
      : position("millsim::position", count),
        velocity("millsim::velocity", count),
        angular_velocity("millsim::angular_velocity", count),
        force("millsim::force", count),
        torque("millsim::torque", count),
        material("millsim::material", count),
        id("millsim::id", count),
        solids("millsim::solid_materials", material_count)
  {
  }

  std::size_t size() const { return position.extent(0); }
};

// Moment of inertia of a solid sphere, I = 2/5·m·r² (kg·m²). Formed where it
// is needed instead of stored: 8 bytes less per particle, and one load less
// per contact partner.
KOKKOS_INLINE_FUNCTION Real sphere_inertia(Real mass, Real radius) { return Real(0.4) * mass * radius * radius; }

// Particle i's mass (kg) as mass(i) in a kernel: formed from its material
// and radius.
struct ParticleMass {
  View<Real* [4]> position;
  View<int*> material;
  View<SolidMaterial*> solids;
  explicit ParticleMass(const ParticleState& s) : position(s.position), material(s.material), solids(s.solids) {}
  KOKKOS_INLINE_FUNCTION Real operator()(int i) const { return solids(material(i)).mass(position(i, 3)); }
};

}  // namespace millsim
