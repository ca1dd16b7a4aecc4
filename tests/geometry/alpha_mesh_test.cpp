// The PFEM mesh of a node cloud (geometry/alpha_mesh): against closed forms
// of regular node lattices, where every Delaunay tetrahedron lies in one
// lattice cube and has that cube's circumsphere, R = (√3/2)·h.

#include "geometry/alpha_mesh.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace millsim::geometry {
namespace {

constexpr double h = 0.01;  // m, node spacing

// n × n × n nodes spaced h from `origin`.
void add_lattice(std::vector<Eigen::Vector3d>& nodes, int n, const Eigen::Vector3d& origin)
{
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) nodes.push_back(origin + h * Eigen::Vector3d(i, j, k));
}

TEST(AlphaMesh, LatticeCubeIsMeshedWholeWithItsSurfaceAsBoundary)
{
  std::vector<Eigen::Vector3d> nodes;
  add_lattice(nodes, 6, Eigen::Vector3d::Zero());
  const AlphaMesh mesh = alpha_mesh(nodes, std::vector<double>(nodes.size(), h), 1.2);
  const double side = 5 * h;
  // Round-off of sums: the volume over the tetrahedra of 125 lattice cubes
  // (5 or 6 each, at most 750 rounded additions: 8e-14 relative) to 1e-12
  // relative; the area over the 300 surface triangles (2 per face square,
  // at most 3e-14 relative) to 1e-12·side², which is 1.7e-13 of 6·side².
  EXPECT_NEAR(mesh.volume(nodes), side * side * side, 1e-12 * side * side * side);
  EXPECT_NEAR(mesh.boundary_area(nodes), 6 * side * side, 1e-12 * side * side);
  EXPECT_EQ(mesh.tetrahedra.size(), static_cast<std::size_t>(mesh.delaunay_tetrahedra));  // nothing dropped
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    bool surface = false;
    for (int d = 0; d < 3; ++d) surface = surface || nodes[i][d] < 0.5 * h || nodes[i][d] > side - 0.5 * h;
    EXPECT_EQ(mesh.on_boundary[i], surface) << i;
    EXPECT_TRUE(mesh.in_fluid[i]) << i;
  }
  // Faces point out of the fluid: the divergence theorem with x gives the volume.
  double flux = 0;
  for (const auto& f : mesh.boundary_faces) {
    const Eigen::Vector3d &a = nodes[f[0]], &b = nodes[f[1]], &c = nodes[f[2]];
    flux += 0.5 * (b - a).cross(c - a).dot((a + b + c) / 3) / 3;
  }
  EXPECT_NEAR(flux, side * side * side, 1e-12 * side * side * side);
}

TEST(AlphaMesh, ThresholdIsTheCircumradiusOverTheSpacing)
{
  // Every tetrahedron of the lattice has R = (√3/2)·h = 0.866·h.
  std::vector<Eigen::Vector3d> nodes;
  add_lattice(nodes, 4, Eigen::Vector3d::Zero());
  const std::vector<double> spacing(nodes.size(), h);
  EXPECT_TRUE(alpha_mesh(nodes, spacing, 0.86).tetrahedra.empty());
  const AlphaMesh all = alpha_mesh(nodes, spacing, 0.87);
  // Round-off of the sum over the tetrahedra of 27 lattice cubes (at most
  // 162 rounded additions: 2e-14 relative), to 1e-12 relative; the same
  // for the doubled spacing below.
  EXPECT_NEAR(all.volume(nodes), 27 * h * h * h, 1e-12 * 27 * h * h * h);
  // The per-node spacing enters as the mean over a tetrahedron's nodes: twice
  // the spacing halves the α needed.
  EXPECT_NEAR(alpha_mesh(nodes, std::vector<double>(nodes.size(), 2 * h), 0.44).volume(nodes), 27 * h * h * h, 1e-12 * 27 * h * h * h);
}

TEST(AlphaMesh, GapsAndDetachedNodesAreNotBridged)
{
  // Two lattice cubes 3h apart (Delaunay bridges them with tetrahedra of
  // R ≥ 1.5·h) and one node 3h above the first.
  std::vector<Eigen::Vector3d> nodes;
  add_lattice(nodes, 5, Eigen::Vector3d::Zero());
  const std::size_t first = nodes.size();
  add_lattice(nodes, 5, Eigen::Vector3d(7 * h, 0, 0));
  nodes.push_back(Eigen::Vector3d(2 * h, 2 * h, 7 * h));
  const AlphaMesh mesh = alpha_mesh(nodes, std::vector<double>(nodes.size(), h), 1.2);
  const double cube = std::pow(4 * h, 3);
  EXPECT_LT(mesh.tetrahedra.size(), static_cast<std::size_t>(mesh.delaunay_tetrahedra));
  // Round-off of sums: the volume over the tetrahedra of 2 × 64 lattice
  // cubes (at most 768 rounded additions: 8e-14 relative) to 1e-12·cube,
  // 5e-13 of 2·cube; the area over the 384 surface triangles to 1e-12·h²,
  // 5e-15 of 192·h². That is below the worst case of 384 rounded additions
  // (4e-14) but about four times their √N estimate (1.3e-15): a margin over
  // the measured sum, not a bound on its round-off.
  EXPECT_NEAR(mesh.volume(nodes), 2 * cube, 1e-12 * cube);
  EXPECT_NEAR(mesh.boundary_area(nodes), 2 * 6 * 16 * h * h, 1e-12 * h * h);
  for (const auto& t : mesh.tetrahedra) {
    const bool in_first = static_cast<std::size_t>(t[0]) < first;
    for (int k = 1; k < 4; ++k) EXPECT_EQ(static_cast<std::size_t>(t[k]) < first, in_first);
  }
  EXPECT_FALSE(mesh.in_fluid.back());
  EXPECT_FALSE(mesh.on_boundary.back());
}

TEST(AlphaMesh, TetrahedraOfWallNodesOnlyAreDropped)
{
  // A 6³ lattice cube with walls on its floor and on one side: the
  // tetrahedra with all four nodes on those walls lie along their common
  // edge (each lattice cube there has at most two nodes off the walls), so
  // exactly those go; walls on the floor alone leave the cube whole (no
  // tetrahedron has four nodes on one plane).
  std::vector<Eigen::Vector3d> nodes;
  add_lattice(nodes, 6, Eigen::Vector3d::Zero());
  const std::vector<double> spacing(nodes.size(), h);
  std::vector<char> floor(nodes.size()), floor_and_side(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    floor[i] = nodes[i].z() < 0.5 * h;
    floor_and_side[i] = floor[i] || nodes[i].x() < 0.5 * h;
  }
  const AlphaMesh whole = alpha_mesh(nodes, spacing, 1.2);
  EXPECT_EQ(alpha_mesh(nodes, spacing, 1.2, DelaunayThreads::one, floor).tetrahedra.size(), whole.tetrahedra.size());
  const AlphaMesh cut = alpha_mesh(nodes, spacing, 1.2, DelaunayThreads::one, floor_and_side);
  std::size_t wall_only = 0;
  for (const auto& t : whole.tetrahedra)
    wall_only += floor_and_side[t[0]] && floor_and_side[t[1]] && floor_and_side[t[2]] && floor_and_side[t[3]];
  EXPECT_GT(wall_only, 0u);
  EXPECT_EQ(cut.tetrahedra.size(), whole.tetrahedra.size() - wall_only);
  for (const auto& t : cut.tetrahedra)
    EXPECT_FALSE(floor_and_side[t[0]] && floor_and_side[t[1]] && floor_and_side[t[2]] && floor_and_side[t[3]]);
  EXPECT_THROW(alpha_mesh(nodes, spacing, 1.2, DelaunayThreads::one, std::vector<char>(3, 1)), std::invalid_argument);
}

TEST(AlphaMesh, ParallelDelaunayGivesTheSameMesh)
{
  if (!parallel_delaunay_available()) GTEST_SKIP() << "this build has no TBB";
  // Jittered (general position: the Delaunay tetrahedralisation is unique).
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> jitter(-0.2 * h, 0.2 * h);
  std::vector<Eigen::Vector3d> nodes;
  add_lattice(nodes, 20, Eigen::Vector3d::Zero());
  for (auto& x : nodes) x += Eigen::Vector3d(jitter(random), jitter(random), jitter(random));
  const std::vector<double> spacing(nodes.size(), h);
  auto sorted = [](AlphaMesh m) {
    for (auto& t : m.tetrahedra) std::sort(t.begin(), t.end());
    std::sort(m.tetrahedra.begin(), m.tetrahedra.end());
    return m.tetrahedra;
  };
  const AlphaMesh one = alpha_mesh(nodes, spacing, 1.3, DelaunayThreads::one);
  const AlphaMesh all = alpha_mesh(nodes, spacing, 1.3, DelaunayThreads::all);
  EXPECT_EQ(one.delaunay_tetrahedra, all.delaunay_tetrahedra);
  EXPECT_EQ(sorted(one), sorted(all));
  EXPECT_EQ(one.boundary_faces.size(), all.boundary_faces.size());
}

TEST(AlphaMesh, ThePreviousDomainKeepsWhatTheAlphaTestDropsInsideIt)
{
  // A lattice stretched to 2.5·h along x: every tetrahedron lies in one
  // 2.5h × h × h cell and has its circumsphere, R = half the diagonal =
  // 1.44·h > 1.3·h, so the α test alone drops them all; none has an edge
  // longer than that diagonal, 2.87·h, and every one has an edge of 2.5·h.
  std::vector<Eigen::Vector3d> nodes;
  add_lattice(nodes, 5, Eigen::Vector3d::Zero());
  for (auto& x : nodes) x.x() *= 2.5;
  const std::vector<double> spacing(nodes.size(), h);
  const double block = 10 * h * 4 * h * 4 * h;
  EXPECT_TRUE(alpha_mesh(nodes, spacing, 1.3).tetrahedra.empty());
  // The domain before: the whole block (its own mesh at α = 2, which keeps
  // every tetrahedron), or its half x < 5·h (two of its four cells along x).
  const AlphaMesh whole = alpha_mesh(nodes, spacing, 2.0);
  ASSERT_NEAR(whole.volume(nodes), block, 1e-12 * block);
  std::vector<std::array<int, 4>> half;
  for (const auto& t : whole.tetrahedra)
    if (nodes[t[0]].x() + nodes[t[1]].x() + nodes[t[2]].x() + nodes[t[3]].x() < 4 * 5 * h) half.push_back(t);
  const TetrahedraLocator all_before(nodes, whole.tetrahedra, 2 * h), half_before(nodes, half, 2 * h);
  auto kept_volume = [&](const TetrahedraLocator& before, double longest_edge, double lowest_quality) {
    return alpha_mesh(nodes, spacing, 1.3, DelaunayThreads::one, {}, {&before, longest_edge, lowest_quality}).volume(nodes);
  };
  // Sums of 64 cell volumes: round-off 1e-12 relative.
  EXPECT_NEAR(kept_volume(all_before, 4, 0.1), block, 1e-12 * block);
  EXPECT_NEAR(kept_volume(half_before, 4, 0.1), block / 2, 1e-12 * block);
  // Shorter edges than 2.5·h, or a mean ratio above 0.9 (no tetrahedron of
  // these cells is that regular): nothing kept.
  EXPECT_EQ(kept_volume(all_before, 2.4, 0.1), 0);
  EXPECT_EQ(kept_volume(all_before, 4, 0.9), 0);
}

TEST(AlphaMesh, RefusesMismatchedOrNonPositiveInput)
{
  const std::vector<Eigen::Vector3d> nodes(4, Eigen::Vector3d::Zero());
  EXPECT_THROW(alpha_mesh(nodes, std::vector<double>(3, h), 1.2), std::invalid_argument);
  EXPECT_THROW(alpha_mesh(nodes, std::vector<double>(4, 0.0), 1.2), std::invalid_argument);
  EXPECT_THROW(alpha_mesh(nodes, std::vector<double>(4, h), 0.0), std::invalid_argument);
  const std::vector<Eigen::Vector3d> corners{{0, 0, 0}, {h, 0, 0}, {0, h, 0}, {0, 0, h}};
  const TetrahedraLocator before(corners, {{0, 1, 2, 3}}, h);
  EXPECT_THROW(alpha_mesh(corners, std::vector<double>(4, h), 1.2, DelaunayThreads::one, {}, {&before, 0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace millsim::geometry
