#pragma once
// Closest point of a triangle to a point, and which feature of the triangle
// it lies on (the face, one of the three edges, or one of the three
// vertices). The feature decides, for a sphere touching a mesh, which of the
// contacts found on neighbouring triangles is the same contact (see
// kernels/mesh_contact.hpp).
//
// Method: the Voronoi regions of the triangle's features, tested in turn with
// the barycentric coordinates of the projection (Ericson, Real-Time Collision
// Detection, 2005, Sec. 5.1.5): the vertex regions first, then the edges, and
// the face when the projection lies inside.

#include "vector_math.hpp"

namespace millsim {

// Feature of triangle (a, b, c) that holds the closest point.
enum TriangleFeature : int {
  triangle_face = 0,
  triangle_edge_ab = 1,
  triangle_edge_bc = 2,
  triangle_edge_ca = 3,
  triangle_vertex_a = 4,
  triangle_vertex_b = 5,
  triangle_vertex_c = 6,
};

struct TrianglePoint {
  Vec3 point;   // m
  int feature;  // TriangleFeature
};

KOKKOS_INLINE_FUNCTION TrianglePoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c)
{
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const Real d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return {a, triangle_vertex_a};

  const Vec3 bp = p - b;
  const Real d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return {b, triangle_vertex_b};

  const Real vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const Real v = d1 / (d1 - d3);
    return {a + v * ab, triangle_edge_ab};
  }

  const Vec3 cp = p - c;
  const Real d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return {c, triangle_vertex_c};

  const Real vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const Real w = d2 / (d2 - d6);
    return {a + w * ac, triangle_edge_ca};
  }

  const Real va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const Real w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), triangle_edge_bc};
  }

  // Inside the face: barycentric coordinates of the projection.
  const Real denominator = 1 / (va + vb + vc);
  const Real v = vb * denominator, w = vc * denominator;
  return {a + v * ab + w * ac, triangle_face};
}

}  // namespace millsim
