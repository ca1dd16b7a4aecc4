#pragma once
// The grinding-media model of a run: contact search, particle and wall
// contact forces, the collision spectrum, and the failure limits that belong
// to them (overlap, particles leaving the domain).

#include "kernels/contact_forces.hpp"
#include "kernels/mesh_contact.hpp"
#include "mesh_parts.hpp"
#include "solver/coupling/mesh_upload.hpp"
#include "solver/scene/scene.hpp"

#include <optional>
#include <string>
#include <vector>

namespace millsim::dem {

class DemModel {
public:
  DemModel(const scene::Scene& scene, ParticleState& state, const MeshParts& meshes);

  // Rebuilds the neighbour list (and reorders the particles) when some
  // particle has moved half the skin. Throws SimulationError when a particle
  // has left the domain.
  void update_contact_search(ParticleState& state, long long step, double time);

  // Grows every particle by `factor` (particles.initial_size_ratio); the
  // growth counts against the neighbour skin until the next rebuild.
  void grow(ParticleState& state, Real factor);

  // Forces and torques at the current positions from particle, wall and mesh
  // contacts, with the mesh parts at their angles at `time`. Throws
  // SimulationError for an overlap above contact.max_overlap_ratio.
  void compute_forces(ParticleState& state, Real dt, long long step, double time)
  {
    compute_particle_forces(state, dt);
    compute_mesh_forces(state, dt, time);
    check_overlaps(state, step, time);
  }
  // The same in three parts, for timing them apart: particle and analytic
  // wall contacts; mesh contacts; the overlap check of both.
  void compute_particle_forces(ParticleState& state, Real dt);
  void compute_mesh_forces(ParticleState& state, Real dt, double time);
  void check_overlaps(const ParticleState& state, long long step, double time) const;

  const ContactSummary& last_particle_contacts() const { return particles_; }
  const ContactSummary& last_wall_contacts() const { return walls_; }
  // Walls and meshes together.
  long long last_wall_contact_count() const { return walls_.wall_contacts + meshes_.contacts.wall_contacts; }
  // Torque the drive applies to each mesh part about its axis, N·m, at the
  // last force evaluation (minus the contacts' torque on the part), and the
  // power it delivers, Σ T·ω, W.
  std::vector<double> drive_torques() const;
  double drive_power() const;
  // Work put into every contact at the last force evaluation, J
  // (ContactSummary::absorbed_work of particles, walls and meshes).
  double absorbed_work() const { return particles_.absorbed_work + walls_.absorbed_work + meshes_.contacts.absorbed_work; }
  std::vector<double> wear_depth() const;  // m, per triangle, parts in order
  long long rebuild_count() const { return search_.rebuild_count(); }
  std::vector<long long> collision_counts() const;

private:
  ContactSearch search_;
  MaterialPairTable pairs_;
  View<AnalyticWall*> walls_device_;
  WallContacts wall_contacts_;
  std::vector<scene::PartRotation> rotations_;
  MeshWalls mesh_walls_;
  coupling::HostParts host_parts_;
  MeshContacts mesh_contacts_;
  MeshContactSummary meshes_{};
  std::vector<double> angular_velocity_;  // rad/s, of each part at the last evaluation
  CollisionSpectrum spectrum_;
  Real max_overlap_ratio_;
  Real largest_radius_;            // m, now
  Real growth_since_rebuild_ = 0;  // m, of the largest radius
  scene::Box domain_;
  ContactSummary particles_, walls_;
};

}  // namespace millsim::dem
