#include "box_mesh.hpp"

namespace millsim::geometry {

TriangleMesh make_box_mesh(const std::string& name, const Eigen::Vector3d& lower, const Eigen::Vector3d& upper)
{
  TriangleMesh mesh;
  mesh.name = name;
  // Corner k has bit 0 → x, bit 1 → y, bit 2 → z at the upper bound.
  for (int k = 0; k < 8; ++k)
    mesh.vertices.emplace_back(k & 1 ? upper.x() : lower.x(), k & 2 ? upper.y() : lower.y(), k & 4 ? upper.z() : lower.z());
  // Each face as a quad (a, b, c, d) ordered counter-clockwise seen from inside.
  const int faces[6][4] = {
      {0, 1, 3, 2},  // z = lower, normal +z
      {4, 6, 7, 5},  // z = upper, normal −z
      {0, 4, 5, 1},  // y = lower, normal +y
      {2, 3, 7, 6},  // y = upper, normal −y
      {0, 2, 6, 4},  // x = lower, normal +x
      {1, 5, 7, 3},  // x = upper, normal −x
  };
  for (const auto& f : faces) {
    mesh.triangles.push_back({f[0], f[1], f[2]});
    mesh.triangles.push_back({f[0], f[2], f[3]});
  }
  return mesh;
}

}  // namespace millsim::geometry
