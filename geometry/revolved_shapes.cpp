#include "revolved_shapes.hpp"

#include <cmath>
#include <stdexcept>

namespace millsim::geometry {

namespace {

Eigen::Vector3d on_circle(const Revolution& r, double radius, int k, double z)
{
  const double angle = 2 * M_PI * k / r.segments;
  return r.centre + Eigen::Vector3d(radius * std::cos(angle), radius * std::sin(angle), z);
}

void check(const Revolution& r, int rings)
{
  if (r.segments < 3) throw std::invalid_argument("a surface of revolution needs at least 3 segments");
  if (rings < 1) throw std::invalid_argument("a surface of revolution needs at least 1 ring");
}

// Two triangles for the quad (a, b, c, d) in counter-clockwise order seen
// from the side the normal points to.
void add_quad(TriangleMesh& mesh, int a, int b, int c, int d)
{
  mesh.triangles.push_back({a, b, c});
  mesh.triangles.push_back({a, c, d});
}

}  // namespace

void add_tube(TriangleMesh& mesh, const Revolution& r, double radius, double z0, double z1, int rings, bool inward)
{
  check(r, rings);
  const int first = static_cast<int>(mesh.vertices.size());
  for (int j = 0; j <= rings; ++j)
    for (int k = 0; k < r.segments; ++k) mesh.vertices.push_back(on_circle(r, radius, k, z0 + (z1 - z0) * j / rings));
  const auto at = [&](int j, int k) { return first + j * r.segments + (k % r.segments); };
  for (int j = 0; j < rings; ++j)
    for (int k = 0; k < r.segments; ++k) {
      // Seen from outside, (k, j) → (k+1, j) → (k+1, j+1) → (k, j+1) runs counter-clockwise.
      if (inward)
        add_quad(mesh, at(j, k), at(j + 1, k), at(j + 1, k + 1), at(j, k + 1));
      else
        add_quad(mesh, at(j, k), at(j, k + 1), at(j + 1, k + 1), at(j + 1, k));
    }
}

void add_ring(TriangleMesh& mesh, const Revolution& r, double z, double inner, double outer, int rings, bool up)
{
  check(r, rings);
  const int first = static_cast<int>(mesh.vertices.size());
  const bool full = inner <= 0;
  int centre = -1;
  if (full) {
    centre = first;
    mesh.vertices.push_back(r.centre + Eigen::Vector3d(0, 0, z));
  }
  const int ring0 = static_cast<int>(mesh.vertices.size());
  const int first_ring = full ? 1 : 0;
  for (int j = first_ring; j <= rings; ++j)
    for (int k = 0; k < r.segments; ++k) mesh.vertices.push_back(on_circle(r, inner + (outer - inner) * j / rings, k, z));
  const auto at = [&](int j, int k) { return ring0 + (j - first_ring) * r.segments + (k % r.segments); };
  // Seen from +z, increasing k runs counter-clockwise.
  for (int k = 0; full && k < r.segments; ++k) {
    if (up)
      mesh.triangles.push_back({centre, at(1, k), at(1, k + 1)});
    else
      mesh.triangles.push_back({centre, at(1, k + 1), at(1, k)});
  }
  for (int j = first_ring; j < rings; ++j)
    for (int k = 0; k < r.segments; ++k) {
      if (up)
        add_quad(mesh, at(j, k), at(j + 1, k), at(j + 1, k + 1), at(j, k + 1));
      else
        add_quad(mesh, at(j, k), at(j, k + 1), at(j + 1, k + 1), at(j + 1, k));
    }
}

}  // namespace millsim::geometry
