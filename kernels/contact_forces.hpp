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
  long long touching_slots = 0;  // particle–particle slots in contact (2 per pair)
  long long wall_contacts = 0;
};

// Sets force and torque of every particle to the sum over its neighbour-list
// contacts; updates springs and touching flags; counts new collisions.
ContactSummary particle_contact_forces(const ParticleState& state, NeighborList& list, const MaterialPairTable& pairs, Real dt,
                                       const CollisionSpectrum& spectrum);

// Adds the forces and torques of the analytic walls.
ContactSummary wall_contact_forces(const ParticleState& state, WallHistory& history, const View<AnalyticWall*>& walls,
                                   const MaterialPairTable& pairs, Real dt);

}  // namespace millsim
