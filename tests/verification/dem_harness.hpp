#pragma once
// A few particles and walls stepped with the production kernels (contact
// search, contact forces, velocity Verlet), for tests against closed forms.

#include "kernels/contact_forces.hpp"
#include "kernels/mesh_contact.hpp"
#include "kernels/motion_integration.hpp"
#include "solver/coupling/dem_tables.hpp"
#include "solver/coupling/mesh_upload.hpp"
#include "solver/coupling/particle_transfer.hpp"

#include <cmath>
#include <vector>

namespace millsim::testing {

// ζ for a restitution coefficient e (VALIDATION.md §1).
inline double damping_ratio_for(double e)
{
  if (e >= 1) return 0;
  const double l = std::log(e);
  return -l / std::sqrt(M_PI * M_PI + l * l);
}

inline AnalyticWall plane_wall(Vec3 point, Vec3 normal, double stiffness)
{
  AnalyticWall w{};
  w.shape = WallShape::plane;
  w.point = point;
  w.direction = normal;
  w.material = 0;
  // Rigid-wall limit of the series spring: with the particle's factor s = 2k
  // and the wall's s_w = 2k, the contact stiffness is k.
  w.stiffness_constant = 2 * stiffness;
  return w;
}

class DemHarness {
public:
  // One material; `stiffness` is the normal stiffness of a contact between
  // two of these particles, and of a particle with a wall.
  DemHarness(const coupling::InitialParticles& particles, double stiffness, const MaterialPair& pair, const std::vector<AnalyticWall>& walls,
             Real lower = -1, Real upper = 1)
      : state_(upload(particles, stiffness)), search_(grid(particles, lower, upper), max_radius(particles) * 0.3, particles.radius.size())
  {
    pairs_ = MaterialPairTable("test::pairs", 1, 1);
    auto host_pairs = Kokkos::create_mirror_view(pairs_);
    host_pairs(0, 0) = pair;
    Kokkos::deep_copy(pairs_, host_pairs);
    walls_ = View<AnalyticWall*>("test::walls", walls.size());
    auto host_walls = Kokkos::create_mirror_view(walls_);
    for (std::size_t k = 0; k < walls.size(); ++k) host_walls(k) = walls[k];
    Kokkos::deep_copy(walls_, host_walls);
    if (!walls.empty()) wall_contacts_ = WallContacts(walls.size());
    spectrum_.lowest_energy = 1e-15;
    spectrum_.bins_per_decade = 10;
    spectrum_.counts = View<long long*>("test::spectrum", 160);
    forces(0);
  }

  // Triangle-mesh parts (material 0, the contact stiffness `stiffness` as for
  // an analytic wall), each turning at angular_velocity[p] rad/s about
  // `axis` through `axis_point` from angle 0 at time 0.
  void use_meshes(std::vector<geometry::TriangleMesh> meshes, double stiffness, std::vector<double> angular_velocity = {},
                  Vec3 axis_point = {0, 0, 0}, Vec3 axis = {0, 0, 1}, double wear_coefficient = 0)
  {
    meshes_ = std::move(meshes);
    angular_velocity_ = angular_velocity;
    angular_velocity_.resize(meshes_.size(), 0.0);
    std::vector<coupling::MeshPartInput> parts;
    Real reach = 0;
    for (const auto& mesh : meshes_) parts.push_back({&mesh, 0, 0, 2 * stiffness, axis_point, axis});
    auto radius = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state_.position);
    for (std::size_t i = 0; i < radius.extent(0); ++i) reach = std::max(reach, radius(i, 3));
    mesh_walls_ = coupling::upload_mesh_walls(parts, reach, search_.skin(), wear_coefficient);
    // The search may have been built already: list the particles near the meshes now.
    mesh_contacts_ = MeshContacts();
    mesh_contacts_.update(state_, mesh_walls_, search_.permutation());
    forces(0);
  }

  void step(Real dt, const Vector3& gravity = {0, 0, 0})
  {
    kick_and_drift(state_, gravity, dt);
    time_ += dt;
    forces(dt);
    half_kick(state_, gravity, dt);
  }

  // Host copies, indexed by particle id.
  template <class Field>
  std::vector<Vec3> by_id(const Field& field) const
  {
    auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), field);
    auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state_.id);
    std::vector<Vec3> out(host.extent(0));
    for (std::size_t i = 0; i < out.size(); ++i) out[id(i)] = {host(i, 0), host(i, 1), host(i, 2)};
    return out;
  }
  std::vector<Vec3> positions() const { return by_id(state_.position); }
  std::vector<Vec3> velocities() const { return by_id(state_.velocity); }
  std::vector<Vec3> angular_velocities() const { return by_id(state_.angular_velocity); }
  std::vector<Vec3> forces_by_id() const { return by_id(state_.force); }
  const ContactSummary& last_pairs() const { return pairs_summary_; }
  const ContactSummary& last_walls() const { return walls_summary_; }
  const MeshContactSummary& last_meshes() const { return mesh_summary_; }
  std::vector<double> wear_depth() const { return coupling::download_wear(mesh_walls_); }
  ParticleState& state() { return state_; }
  // Collision spectrum: bins of 0.1 decade from 1e-15 J.
  std::vector<long long> collision_counts() const { return coupling::download_counts(spectrum_.counts); }

private:
  static ParticleState upload(coupling::InitialParticles p, double stiffness)
  {
    for (SolidMaterial& solid : p.solids) solid = SolidMaterial{solid.density, 0, 2 * stiffness};  // series of two equal springs: k
    return coupling::upload_particles(p);
  }
  static Real max_radius(const coupling::InitialParticles& p)
  {
    Real r = 0;
    for (double x : p.radius) r = std::max(r, x);
    return r;
  }
  static CellGrid grid(const coupling::InitialParticles& p, Real lower, Real upper)
  {
    const Real lo[3] = {lower, lower, lower}, hi[3] = {upper, upper, upper};
    return make_cell_grid(lo, hi, 2.6 * max_radius(p), p.radius.size());
  }
  void forces(Real dt)
  {
    if (search_.needs_rebuild(state_)) {
      search_.rebuild(state_);
      if (walls_.extent(0) > 0) wall_contacts_.update(state_, walls_, search_.skin(), search_.permutation());
      if (!meshes_.empty()) mesh_contacts_.update(state_, mesh_walls_, search_.permutation());
    }
    pairs_summary_ = particle_contact_forces(state_, search_.list(), pairs_, dt, spectrum_);
    if (walls_.extent(0) > 0) walls_summary_ = wall_contact_forces(state_, wall_contacts_, walls_, pairs_, dt);
    if (!meshes_.empty()) {
      std::vector<double> angle;
      for (double w : angular_velocity_) angle.push_back(w * time_);
      coupling::set_part_motion(mesh_walls_, host_parts_, angle, angular_velocity_);
      mesh_summary_ = mesh_contact_forces(state_, mesh_walls_, mesh_contacts_, pairs_, dt);
    }
  }

  ParticleState state_;
  ContactSearch search_;
  MaterialPairTable pairs_;
  View<AnalyticWall*> walls_;
  WallContacts wall_contacts_;
  CollisionSpectrum spectrum_;
  ContactSummary pairs_summary_, walls_summary_;
  std::vector<geometry::TriangleMesh> meshes_;
  std::vector<double> angular_velocity_;
  MeshWalls mesh_walls_;
  coupling::HostParts host_parts_;
  MeshContacts mesh_contacts_;
  MeshContactSummary mesh_summary_{};
  double time_ = 0;
};

inline coupling::InitialParticles spheres(const std::vector<Vec3>& x, const std::vector<Vec3>& v, double radius, double density)
{
  coupling::InitialParticles p;
  for (std::size_t i = 0; i < x.size(); ++i) {
    p.position.push_back({x[i].x, x[i].y, x[i].z});
    p.velocity.push_back({v[i].x, v[i].y, v[i].z});
    p.radius.push_back(radius);
    p.material.push_back(0);
  }
  p.solids = {SolidMaterial{density, 0, 0}};  // the stiffness comes from the harness
  return p;
}

inline MaterialPair frictionless(double damping_ratio) { return {damping_ratio, 2.0 / 7.0, 0.0, 0.0, 0.0}; }

}  // namespace millsim::testing
