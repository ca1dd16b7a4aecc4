#pragma once
// The PFEM mesh of a cloud of fluid nodes (paper Sec. 3.2.2, steps 2–3): the
// Delaunay tetrahedralisation of the nodes, filtered by the alpha-shape
// criterion to find the fluid domain and its boundary.
//
// Alpha shape as used in the PFEM (Idelsohn, Oñate and Del Pin 2004; Edelsbrunner
// and Mücke 1994): a tetrahedron belongs to the fluid when its circumsphere
// radius R is below α·h, with h the mean of its four nodes' spacings (the
// distance to neighbouring nodes the fluid is resolved with). A regular cube
// cell splits into tetrahedra of R = (√3/2)·h = 0.87·h, so α a little above
// 1 keeps a well-spaced fluid whole, while the long, flat tetrahedra that
// Delaunay spans across a gap, over a concave free surface or to a detached
// droplet have R of several h and are dropped. The faces of kept tetrahedra
// that no other kept tetrahedron shares are the boundary: walls and free
// surface alike (which is which is the boundary conditions' business).

#include <Eigen/Core>

#include <array>
#include <vector>

namespace millsim::geometry {

struct AlphaMesh {
  std::vector<std::array<int, 4>> tetrahedra;      // node indices, positive volume
  std::vector<std::array<int, 3>> boundary_faces;  // node indices, normal (b − a) × (c − a) out of the fluid
  std::vector<char> on_boundary;                   // per node: 1 on a boundary face
  std::vector<char> in_fluid;                      // per node: 1 in some tetrahedron (0: a free node)
  long long delaunay_tetrahedra = 0;               // before the alpha filter

  double volume(const std::vector<Eigen::Vector3d>& nodes) const;          // m³
  double boundary_area(const std::vector<Eigen::Vector3d>& nodes) const;   // m²
};

enum class DelaunayThreads { one, all };

// nodes: m; spacing: per node, m (all > 0); alpha: > 0 (PFEM practice: 1.2–1.5
// in 3D). Of nodes at the same position one is meshed, the others are free.
// Throws std::invalid_argument for sizes that do not match or a non-positive
// spacing or alpha. DelaunayThreads::all builds the triangulation with CGAL's
// parallel (TBB) insertion, and runs the alpha test on every thread, where
// this build has TBB.
//
// solid: per node, 1 for a node on a wall (empty: none). A tetrahedron whose
// four nodes are all on walls holds no fluid (PFEM practice: it spans a
// corner or a concave part of the wall) and is dropped too.
AlphaMesh alpha_mesh(const std::vector<Eigen::Vector3d>& nodes, const std::vector<double>& spacing, double alpha,
                     DelaunayThreads threads = DelaunayThreads::one, const std::vector<char>& solid = {});

// Whether this build can triangulate in parallel (CGAL linked with TBB).
bool parallel_delaunay_available();

}  // namespace millsim::geometry
