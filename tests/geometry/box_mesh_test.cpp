// The box generator against the box it describes: closed, consistently wound,
// normals inwards, and the surface area 2(ab + bc + ca).

#include "geometry/box_mesh.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <map>

namespace millsim::geometry {
namespace {

TEST(BoxMesh, ClosedInwardFacingSurfaceWithTheBoxArea)
{
  const Eigen::Vector3d lower(-0.1, 0.0, 0.2), upper(0.2, 0.5, 0.3);
  const TriangleMesh mesh = make_box_mesh("box", lower, upper);
  ASSERT_EQ(mesh.vertices.size(), 8u);
  ASSERT_EQ(mesh.triangles.size(), 12u);
  const Eigen::Vector3d size = upper - lower, centre = 0.5 * (lower + upper);
  const double area = 2 * (size.x() * size.y() + size.y() * size.z() + size.z() * size.x());
  EXPECT_NEAR(mesh.surface_area(), area, 1e-14 * area);  // sum of 12 terms: round-off only

  std::map<std::pair<int, int>, int> directed_edges;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const Eigen::Vector3d normal = (b - a).cross(c - a);
    EXPECT_GT(normal.dot(centre - (a + b + c) / 3.0), 0.0) << "normal points out of the box";
    for (int k = 0; k < 3; ++k) ++directed_edges[{t[k], t[(k + 1) % 3]}];
  }
  // Closed and consistently oriented: every directed edge once, and its
  // reverse once (18 edges of a triangulated cube, each in two triangles).
  EXPECT_EQ(directed_edges.size(), 36u);
  for (const auto& [edge, count] : directed_edges) {
    EXPECT_EQ(count, 1);
    EXPECT_EQ(directed_edges.count({edge.second, edge.first}), 1u);
  }
}

}  // namespace
}  // namespace millsim::geometry
