#pragma once
// A rigid triangulated shell (casing, shaft, disc, or a box wall): host-side
// vertices and connectivity. Triangles are wound so that their normal,
// (b − a) × (c − a), points into the region that holds the media.

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace millsim::geometry {

enum MeshPatch : int { no_patch = 0, inlet_patch = 1, outlet_patch = 2 };

struct TriangleMesh {
  std::string name;
  std::vector<Eigen::Vector3d> vertices;     // m
  std::vector<std::array<int, 3>> triangles;  // vertex indices
  // Per triangle: 0, or the patch it belongs to (boundary conditions of the
  // fluid); empty when the mesh has no patches.
  std::vector<int> patch;

  double surface_area() const;  // m²
};

}  // namespace millsim::geometry
