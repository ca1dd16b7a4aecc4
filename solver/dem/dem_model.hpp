#pragma once
// The grinding-media model of a run: contact search, particle and wall
// contact forces, the collision spectrum, and the failure limits that belong
// to them (overlap, particles leaving the domain).

#include "kernels/contact_forces.hpp"
#include "solver/scene/scene.hpp"

#include <optional>
#include <string>
#include <vector>

namespace millsim::dem {

class DemModel {
public:
  DemModel(const scene::Scene& scene, ParticleState& state);

  // Rebuilds the neighbour list (and reorders the particles) when some
  // particle has moved half the skin. Throws SimulationError when a particle
  // has left the domain.
  void update_contact_search(ParticleState& state, long long step, double time);

  // Forces and torques at the current positions from particle and wall
  // contacts. Throws SimulationError for an overlap above
  // contact.max_overlap_ratio.
  void compute_forces(ParticleState& state, Real dt, long long step, double time);

  const ContactSummary& last_particle_contacts() const { return particles_; }
  const ContactSummary& last_wall_contacts() const { return walls_; }
  long long rebuild_count() const { return search_.rebuild_count(); }
  std::vector<long long> collision_counts() const;

private:
  ContactSearch search_;
  MaterialPairTable pairs_;
  View<AnalyticWall*> walls_device_;
  WallContacts wall_contacts_;
  CollisionSpectrum spectrum_;
  Real max_overlap_ratio_;
  scene::Box domain_;
  ContactSummary particles_, walls_;
};

}  // namespace millsim::dem
