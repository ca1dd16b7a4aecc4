#pragma once
// Every copy of particle data between host and device goes through here, so
// the transfers of a run can be read off one file.

#include "kernels/particle_state.hpp"
#include "solver/io/results_frame.hpp"

#include <array>
#include <vector>

namespace millsim::coupling {

// Host description of the initial particles (one entry per particle, and
// what mass and stiffness follow from for each material index).
struct InitialParticles {
  std::vector<std::array<double, 3>> position;  // m
  std::vector<std::array<double, 3>> velocity;  // m/s
  std::vector<std::array<double, 3>> angular_velocity;  // rad/s (empty: at rest)
  std::vector<double> radius;                   // m
  std::vector<int> material;                    // index into solids
  std::vector<SolidMaterial> solids;            // [material]: density and stiffness law
};

// Allocates the device state and fills it; ids 0..n−1 in input order.
// Throws std::invalid_argument for a material index without a solid.
ParticleState upload_particles(const InitialParticles& initial);

// The particle fields that the results carry, in id order (the device order
// changes when the contact search reorders). Every field, the positions
// too, is gathered a block of rows at a time while the frame is written, so
// the state must not change before then.
io::PointSet particle_snapshot(const ParticleState& state);

// The stable id of the particle at a device index (for error messages).
int particle_id_at(const ParticleState& state, int index);

}  // namespace millsim::coupling
