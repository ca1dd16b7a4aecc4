#include "triangle_mesh.hpp"

#include <Eigen/Geometry>

namespace millsim::geometry {

double TriangleMesh::surface_area() const
{
  double area = 0;
  for (const auto& t : triangles) {
    const Eigen::Vector3d& a = vertices[t[0]];
    area += 0.5 * (vertices[t[1]] - a).cross(vertices[t[2]] - a).norm();
  }
  return area;
}

}  // namespace millsim::geometry
