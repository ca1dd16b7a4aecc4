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

// Indices of the particles within `margin` of touching some wall, written to
// `candidates`; returns their number. Called after each neighbour-list
// rebuild with margin = skin: a particle moves less than half the skin before
// the next one, so no other particle can reach a (static) wall in between.
int particles_near_walls(const ParticleState& state, const View<AnalyticWall*>& walls, Real margin, const View<int*>& candidates);

// Adds the forces and torques of the analytic walls on the candidate particles.
ContactSummary wall_contact_forces(const ParticleState& state, WallHistory& history, const View<AnalyticWall*>& walls,
                                   const MaterialPairTable& pairs, Real dt, const View<int*>& candidates, int candidate_count);

}  // namespace millsim
