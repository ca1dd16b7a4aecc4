#pragma once
// The scene's rigid triangle-mesh parts: the generated HIG5 ([mill]) and the
// STL parts ([mesh_walls]), each with its material and prescribed rotation.

#include "geometry/hig5_mill.hpp"
#include "geometry/triangle_mesh.hpp"
#include "solver/scene/scene.hpp"

#include <vector>

namespace millsim::dem {

struct MeshPart {
  geometry::TriangleMesh mesh;  // at angle 0
  int material;
  scene::PartRotation rotation;
};

struct MeshParts {
  std::vector<MeshPart> parts;
  double enclosed_volume = 0;  // m³, of the mill casing (0 without [mill])
  double chamber_volume = 0;   // m³, left for media and fluid
  double inlet_area = 0, outlet_area = 0;  // m², of the marked casing triangles
};

// The mill's dimensions ([mill]) for the geometry generator.
geometry::Hig5Dimensions hig5_dimensions(const scene::MillSettings& m);

// Throws InputError naming the key (mill.*, mesh_walls.NAME.file) when a part
// cannot be built or read.
MeshParts build_mesh_parts(const scene::Scene& scene);

// Whether a sphere at x of radius r stays clear of every part (at angle 0):
// at least r from every triangle, not inside a closed solid part (every edge
// in two triangles, normals outwards: a disc) and not outside a closed
// enclosure (normals inwards: the casing), told by the parity of a ray's
// crossings.
class MeshClearance {
public:
  explicit MeshClearance(const std::vector<MeshPart>& parts);
  bool clear(const scene::Vector3& x, double r) const;

private:
  struct Box {
    double lower[3], upper[3];
  };
  bool in_solid(const Eigen::Vector3d& x) const;  // inside a solid part or outside an enclosure
  std::vector<std::array<Eigen::Vector3d, 3>> triangles_;
  std::vector<Box> boxes_;
  std::vector<int> closed_part_;  // per triangle: its part's index when the part is closed, else -1
  std::vector<bool> closed_, solid_;  // per part
  int part_count_ = 0;
};

}  // namespace millsim::dem
