#pragma once
// Triangulated surfaces of revolution about the z axis through a centre
// point: tubes and flat rings, the pieces of the casing, shaft and discs.
// Every piece of one mesh uses the same angular divisions, so the pieces meet
// at common vertices. Normals point out of the solid, into the region that
// holds the media.

#include "triangle_mesh.hpp"

namespace millsim::geometry {

// Vertex k of a ring lies at angle 2πk/segments from the x axis.
struct Revolution {
  Eigen::Vector3d centre;  // m, on the axis (the axis is parallel to z)
  int segments;            // divisions around the axis, at least 3
};

// Tube of the given radius between heights z0 < z1 (relative to the centre),
// with `rings` divisions along z; normals towards the axis when `inward`.
void add_tube(TriangleMesh& mesh, const Revolution& r, double radius, double z0, double z1, int rings, bool inward);

// Flat ring at height z between radii inner < outer (inner = 0: a full disc),
// with `rings` divisions in radius; normal +z when `up`, else −z.
void add_ring(TriangleMesh& mesh, const Revolution& r, double z, double inner, double outer, int rings, bool up);

}  // namespace millsim::geometry
