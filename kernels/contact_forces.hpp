#pragma once
// Contact forces between particles (from the neighbour list) and against the
// analytic walls, with the linear law of laws/linear_contact.hpp.

#include "contact_search.hpp"
#include "laws/linear_contact.hpp"

namespace millsim {

// Per pair of materials; the normal stiffness comes from the particles'
// stiffness factors (series springs), everything else from here.
struct MaterialPair {
  Real normal_damping_ratio;        // ζ_n
  Real tangential_stiffness_ratio;  // k_t / k_n
  Real tangential_damping_ratio;    // ζ_t
  Real sliding_friction;            // μ_s
  Real rolling_friction;            // μ_r
};

// [material i][material j], symmetric.
using MaterialPairTable = View<MaterialPair**>;

enum class WallShape : int { plane = 0, cylinder = 1 };

struct AnalyticWall {
  WallShape shape;
  Vec3 point;      // m: a point of the plane, or of the cylinder axis
  Vec3 direction;  // unit: the plane's normal towards the media, or the cylinder axis
  Real radius;     // m, cylinder only
  int media_inside;  // cylinder: 1 when the media are inside it
  int material;
  // The wall's side of the series spring for a particle of radius r:
  // s_w = stiffness_per_radius·r + stiffness_constant (one of the two is 0).
  Real stiffness_per_radius;  // N/m²
  Real stiffness_constant;    // N/m
};

// Collision spectrum (paper Sec. 4.4, after Beinert et al. 2015): the normal
// energy ½·m*·v_n² of each bead–bead collision at impact (the first step of
// overlap), counted in log-spaced bins.
struct CollisionSpectrum {
  Real lowest_energy;     // J, lower edge of bin 0
  Real bins_per_decade;
  View<long long*> counts;  // bins; the last one collects everything above
};

struct ContactSummary {
  Real max_overlap_ratio = 0;  // max δ / min(r_i, r_j) over every contact
  int worst_particle = -1;     // index of a particle in that contact
  long long touching_pairs = 0;  // particle–particle pairs in contact
  long long wall_contacts = 0;
  Real absorbed_work = 0;      // J, put into these contacts this step (ContactResult::absorbed_power·Δt)
};

// Sets force and torque of every particle to the sum over its neighbour-list
// contacts (each pair evaluated once, colour class by colour class); updates
// springs and touching flags; counts new collisions.
ContactSummary particle_contact_forces(const ParticleState& state, NeighborList& list, const MaterialPairTable& pairs, Real dt,
                                       const CollisionSpectrum& spectrum);

// Distance from x to the wall surface on the media side, and the unit normal
// from the wall towards x.
KOKKOS_INLINE_FUNCTION Real wall_gap(const AnalyticWall& wall, const Vec3& x, Vec3& normal)
{
  if (wall.shape == WallShape::plane) {
    normal = wall.direction;
    return dot(x - wall.point, normal);
  }
  const Vec3 d = x - wall.point;
  const Vec3 radial = d - dot(d, wall.direction) * wall.direction;
  const Real rho = norm(radial);
  const Vec3 outward = rho > 0 ? (1 / rho) * radial : Vec3{1, 0, 0};
  normal = wall.media_inside ? -outward : outward;
  return wall.media_inside ? wall.radius - rho : rho - wall.radius;
}

// Tangential history of one particle against one analytic wall it is near,
// 16 bytes (single-precision spring, as in PairSlot).
struct WallContact {
  float spring[3];     // m
  std::uint32_t link;  // wall index << 1 | touching (1 while the particle overlaps the wall)

  KOKKOS_INLINE_FUNCTION int wall() const { return static_cast<int>(link >> 1); }
  KOKKOS_INLINE_FUNCTION bool touching() const { return (link & 1u) != 0; }
  KOKKOS_INLINE_FUNCTION static WallContact fresh(int wall) { return {{0, 0, 0}, static_cast<std::uint32_t>(wall) << 1}; }
};

// The particles that may touch an analytic wall until the next rebuild of the
// contact search, each with one history per wall it is near. Only these carry
// a history (a particle far from every wall has none, and a particle near one
// wall of a box has one, not one per wall), so the memory goes with the beads
// near the walls, not with all of them.
class WallContacts {
public:
  WallContacts() = default;
  explicit WallContacts(std::size_t wall_count);

  // After a rebuild (which reordered the particles by `permutation`, new →
  // old index): lists the particles within `margin` of a wall, and for each
  // the walls it is within `margin` of, carrying the history of the pairs
  // listed before. With margin = skin: a particle moves less than half the
  // skin before the next rebuild, so it cannot reach a (static) wall it was
  // not listed against.
  void update(const ParticleState& state, const View<AnalyticWall*>& walls, Real margin, const View<int*>& permutation);

  int count() const { return count_; }
  const View<int*>& particles() const { return particles_; }  // [candidate] → particle index, increasing
  // Candidate q's contacts are contacts()(offsets()(q)) .. contacts()(offsets()(q + 1) − 1), in wall order.
  const View<int*>& offsets() const { return offsets_; }
  const View<WallContact*>& contacts() const { return contacts_; }

private:
  int count_ = 0, previous_count_ = 0;
  View<int*> particles_, previous_particles_;
  View<int*> offsets_, previous_offsets_;
  View<WallContact*> contacts_, previous_contacts_;
};

// Adds the forces and torques of the analytic walls on the listed particles.
ContactSummary wall_contact_forces(const ParticleState& state, WallContacts& contacts, const View<AnalyticWall*>& walls,
                                   const MaterialPairTable& pairs, Real dt);

}  // namespace millsim
