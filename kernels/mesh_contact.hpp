#pragma once
// Contacts of the spheres with rigid triangle meshes (casing, shaft, discs,
// STL parts), each part fixed or rotating about an axis at a prescribed
// speed, with the contact torque on each part and Archard wear per triangle.
//
// Frames: a part's triangles are stored in its body frame (the lab frame at
// angle 0), binned there once; a particle is rotated into the body frame of
// each part, so a rotating part is never re-binned.
//
// Features: a sphere near a shared edge or vertex finds the same contact on
// several triangles. The closest point of each triangle names a feature
// (face, edge or vertex; edges and vertices carry ids shared between the
// triangles that meet there) and a contact counts once:
//  - a face contact always counts;
//  - an edge contact counts unless a face contact of a triangle with that
//    edge exists (the sphere is over that face: the edge point is farther
//    and the same contact), or the edge was already counted;
//  - a vertex contact counts unless a face or counted edge contact of a
//    triangle with that vertex exists, or the vertex was already counted;
//  - two contacts of one part at the same point (a tie in rounding, e.g. a
//    sphere exactly over a shared edge that both triangles see as face) are one.
// So a sphere sliding over a flat, finely meshed wall feels one contact, and
// one resting on a convex edge or corner feels one, not two or six.

#include "contact_forces.hpp"
#include "laws/triangle_distance.hpp"

#include <Kokkos_ScatterView.hpp>

namespace millsim {

// Parts per scene (casing, shaft, nine discs, STL parts): the torque
// reduction carries one sum per part.
constexpr int max_mesh_parts = 32;

// Rotation of a part about a fixed axis; the angle (as its cosine and sine)
// and the speed are set by the host each step from the prescribed motion.
struct PartMotion {
  Vec3 axis_point;         // m, a point of the axis
  Vec3 axis;               // unit
  Real cos_angle = 1;      // of the rotation body frame → lab frame
  Real sin_angle = 0;
  Real angular_velocity;   // rad/s, about axis (right-handed)
};

struct MeshPart {
  PartMotion motion;
  int material;
  // Wall side of the series spring, as for AnalyticWall.
  Real stiffness_per_radius;  // N/m²
  Real stiffness_constant;    // N/m
  // The part's extent about its axis, grown by the largest contact reach:
  // axial coordinate range along the axis from axis_point, and the squared
  // largest distance from the axis. Both are unchanged by the rotation, so a
  // particle out of this reach skips the part before being rotated into it.
  Real axial_lower, axial_upper;  // m
  Real radial_reach2;             // m²
  // Uniform bins over the part's body-frame bounding box grown by the
  // largest contact reach: bin b lists every triangle within that reach of it.
  Real bin_lower[3];  // m
  Real bin_size_inverse;  // 1/m, of the bins' edge
  int bins[3];
  int first_bin;      // offset of this part's bins in MeshWalls::bin_start
};

// Where the parts that turn about one common axis (or stand still) can be
// touched, in coordinates the rotation leaves unchanged: the axial coordinate
// along that axis and the squared distance from it. Cell (a, b) carries bit p
// when a point in it may lie within the largest radius and the contact
// search's skin of a triangle of part p, so a particle in a cell without bits
// skips those parts before any rotation or bin lookup (most particles of a
// mill are far from every wall), and with none near at all, it has no mesh
// contact and only its history to clear. Parts about another axis are
// `loose_parts`, tested by their own reach.
struct RevolvedFootprint {
  Vec3 axis_point{0, 0, 0};  // m
  Vec3 axis{0, 0, 1};        // unit
  Real axial_lower = 0;             // m
  Real axial_cell_inverse = 0;      // 1/m
  Real radial2_cell_inverse = 0;    // 1/m²
  int axial_cells = 0, radial_cells = 0;
  View<unsigned*> cells;            // a + axial_cells·b: one bit per part
  unsigned loose_parts = 0;

  KOKKOS_INLINE_FUNCTION unsigned parts_near(const Vec3& x) const
  {
    const Vec3 from = x - axis_point;
    const Real axial = dot(from, axis);
    const Real a = (axial - axial_lower) * axial_cell_inverse;
    const Real b = (dot(from, from) - axial * axial) * radial2_cell_inverse;  // ≥ −round-off: truncates to cell 0
    if (!(a >= 0 && a < axial_cells && b < radial_cells)) return loose_parts;
    return loose_parts | cells(static_cast<int>(a) + axial_cells * static_cast<int>(b));
  }
};

struct MeshWalls {
  View<MeshPart*> parts;
  RevolvedFootprint footprint;
  View<Real* [12]> corners;  // m, body frame: a, b, c, then the unit normal (b − a) × (c − a)/|…|
  // part, then the ids of edges ab, bc, ca, then of vertices a, b, c (ids
  // unique over all parts: an edge or vertex shared by two triangles has one id)
  View<int* [7]> topology;
  View<Real*> area;           // m²
  View<int*> bin_start;       // all parts' bins + 1
  View<int*> bin_triangles;   // triangle indices, bin by bin
  View<Real*> wear_depth;     // m, Archard, accumulated per triangle
  // The step's wear adds. With OpenMP each thread adds into a copy of its
  // own, and the copies are then added to wear_depth in thread order: with the
  // kernel's static schedule each thread meets its contacts in candidate
  // order, so the wear is the same to the bit from run to run
  // (docs/verification.md, Reproducibility). Atomic adds from both threads
  // to one triangle would be summed in the order the threads got there.
  // Serial adds into wear_depth itself; a GPU adds into it atomically.
  Kokkos::Experimental::ScatterView<Real*, View<Real*>::array_layout, DeviceType> wear_added;
  int edge_count = 0;
  int vertex_count = 0;
  Real wear_coefficient = 0;  // k/H, 1/Pa: wear depth rate (k/H)·p·|v_slide|

  int triangle_count() const { return static_cast<int>(area.extent(0)); }
  int part_count() const { return static_cast<int>(parts.extent(0)); }
};

// Tangential history of one particle against one mesh feature.
struct MeshContact {
  float spring[3];  // m
  int feature;      // face: triangle; edge: T + edge id; vertex: T + E + vertex id; -1: free
};

// Contacts a particle keeps a history for at once (floor, casing and disc at
// a corner: 3); a further simultaneous contact starts its spring afresh each
// step.
constexpr int mesh_contacts_per_particle = 4;

// The particles that may touch a mesh part until the next rebuild of the
// contact search (those the footprint puts near a part), each with its
// contact histories. Only these carry a history, so the memory goes with the
// beads near the mill's walls and discs, not with all of them.
class MeshContacts {
public:
  // After a rebuild of the contact search (which reordered the particles by
  // `permutation`, new → old index), or before the first step: lists the
  // particles in the footprint of `walls` and carries the histories of those
  // listed before. The footprint reaches the search's skin beyond the largest
  // radius (upload_mesh_walls), and a particle moves less than half the skin
  // before the next rebuild, so no other particle can touch a part in between.
  void update(const ParticleState& state, const MeshWalls& walls, const View<int*>& permutation);

  int count() const { return count_; }
  const View<int*>& particles() const { return particles_; }  // [candidate] → particle index, increasing
  const View<MeshContact* [mesh_contacts_per_particle]>& history() const { return history_; }  // [candidate]

private:
  int count_ = 0, previous_count_ = 0;
  View<int*> particles_, previous_particles_;
  View<MeshContact* [mesh_contacts_per_particle]> history_, previous_history_;
};

struct MeshContactSummary {
  ContactSummary contacts;
  Real torque[max_mesh_parts];  // N·m about each part's axis, exerted by the particles on the part
};

// Adds the forces and torques of every mesh contact to the particles, the
// torques on the parts to the summary, and the wear of this step to
// walls.wear_depth.
MeshContactSummary mesh_contact_forces(const ParticleState& state, MeshWalls& walls, MeshContacts& contacts,
                                       const MaterialPairTable& pairs, Real dt);

// Rotation of v about the unit `axis` by the angle whose cosine and sine are
// given (Rodrigues' formula).
KOKKOS_INLINE_FUNCTION Vec3 rotate(const Vec3& v, const Vec3& axis, Real cos_angle, Real sin_angle)
{
  return cos_angle * v + sin_angle * cross(axis, v) + ((1 - cos_angle) * dot(axis, v)) * axis;
}

}  // namespace millsim
