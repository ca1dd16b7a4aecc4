#pragma once
// Host → device: rigid triangle-mesh parts as kernels' MeshWalls (welded
// vertex and edge ids, per-part bins in the body frame), the per-step update
// of the parts' rotation, and the wear back to the host.

#include "geometry/triangle_mesh.hpp"
#include "kernels/mesh_contact.hpp"

#include <vector>

namespace millsim::coupling {

struct MeshPartInput {
  const geometry::TriangleMesh* mesh;  // body frame = lab frame at angle 0
  int material;
  Real stiffness_per_radius;  // wall side of the series spring (as AnalyticWall)
  Real stiffness_constant;
  Vec3 axis_point;  // m
  Vec3 axis;        // unit (any, for a static part)
  bool turns = true;  // false: the part stands still (its axis is then any)
};

// reach: the largest particle radius (a triangle is binned wherever a sphere
// of that radius could touch it); skin: the contact search's (the footprint
// reaches that far beyond the reach, so that MeshContacts lists every
// particle that can touch a part before the next rebuild). Throws
// std::invalid_argument for more than max_mesh_parts parts or a degenerate
// triangle.
MeshWalls upload_mesh_walls(const std::vector<MeshPartInput>& parts, Real reach, Real skin, Real wear_coefficient);

// Host copy of the parts (for setting their angles each step).
using HostParts = View<MeshPart*>::host_mirror_type;

// Sets each part's rotation angle (rad) and angular velocity (rad/s), and
// copies them to the device.
void set_part_motion(MeshWalls& walls, HostParts& host, const std::vector<double>& angle, const std::vector<double>& angular_velocity);

std::vector<double> download_wear(const MeshWalls& walls);

}  // namespace millsim::coupling
