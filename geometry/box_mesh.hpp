#pragma once
#include "triangle_mesh.hpp"

namespace millsim::geometry {

// The six faces of the axis-aligned box [lower, upper] as 12 triangles whose
// normals point inwards (towards the contents).
TriangleMesh make_box_mesh(const std::string& name, const Eigen::Vector3d& lower, const Eigen::Vector3d& upper);

}  // namespace millsim::geometry
