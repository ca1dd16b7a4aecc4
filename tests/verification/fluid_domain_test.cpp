// The fluid through time (solver/pfem/fluid_domain): remeshing only when
// the mesh needs it, and merging nodes that come too close.

#include "fluid_lattice.hpp"

#include "solver/pfem/fluid_box.hpp"
#include "solver/pfem/fluid_domain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace millsim::pfem {
namespace {

// A 10 × 10 × 10 cm box of water on a 2 cm lattice, open at the top, walls
// on the sides and the floor.
FluidNodes water_box()
{
  testing::FluidLattice lattice({6, 6, 6}, 0.02);
  for (std::size_t a = 0; a < lattice.nodes.size(); ++a) {
    const auto at = lattice.at(a);
    lattice.nodes.wall[a] = at.i == 0 || at.j == 0 || at.i == 5 || at.j == 5 || at.k == 0;
  }
  return lattice.nodes;
}

TEST(FluidDomain, WaterAtRestIsMeshedOnceAndStaysHydrostatic)
{
  FluidNodes nodes = water_box();
  const std::size_t count = nodes.size();
  FluidDomain water(std::move(nodes), std::vector<double>(count, 0.02), Fluid::newtonian(1000.0, 1.052e-3));
  const double volume = water.volume();
  for (int s = 0; s < 50; ++s) water.advance(1e-3, Eigen::Vector3d(0, 0, -9.81));
  // Nothing moves (beyond round-off), so the mesh built at the start is
  // never stale.
  EXPECT_EQ(water.remeshes(), 1);
  // The iterative solves leave velocities of round-off (1e-14 m/s): the
  // nodes move by 1e-15 m over the run, the volume by far less than 1e-12.
  EXPECT_NEAR(water.volume(), volume, 1e-12 * volume);
  for (std::size_t a = 0; a < water.nodes().size(); ++a)
    // P1 holds the linear hydrostatic field: round-off only (1e-9 Pa of
    // 981). The wall nodes along the box's bottom edges are in no
    // tetrahedron (those of wall nodes only are dropped) and carry none.
    if (water.mesh().in_fluid[a]) {
      EXPECT_NEAR(water.nodes().pressure[a], 1000.0 * 9.81 * (0.1 - water.nodes().position[a].z()), 1e-9) << a;
    }
}

TEST(FluidDomain, RemeshesWhenANodeHasMovedAQuarterOfItsSpacingAndNotBefore)
{
  // A free block of water (no walls, no gravity) moving at a uniform 1 m/s:
  // the flow keeps it uniform (no shear, p = 0), every node moves 0.1·h a
  // step and no tetrahedron changes shape, so only the displacement
  // trigger (0.25·h since meshing, FluidDomainSettings::remesh_displacement)
  // can fire: after the third step (0.3·h), and again three steps after
  // that remesh, never after the first two.
  const double h = 0.02, speed = 1.0, dt = 0.1 * h / speed;
  testing::FluidLattice lattice({4, 4, 4}, h);
  for (auto& u : lattice.nodes.velocity) u = Eigen::Vector3d(speed, 0, 0);
  const std::size_t count = lattice.nodes.size();
  FluidDomain water(std::move(lattice.nodes), std::vector<double>(count, h), Fluid::newtonian(1000.0, 1.052e-3));
  ASSERT_EQ(water.remeshes(), 1);  // the first meshing
  std::vector<int> remeshed_at;
  for (int s = 1; s <= 6; ++s)
    if (water.advance(dt, Eigen::Vector3d::Zero()).remeshed) remeshed_at.push_back(s);
  EXPECT_EQ(remeshed_at, (std::vector<int>{3, 6}));
  EXPECT_EQ(water.remeshes(), 3);
  // Still uniform: the remeshes left the motion alone (round-off of the solves).
  for (const auto& u : water.nodes().velocity) EXPECT_NEAR((u - Eigen::Vector3d(speed, 0, 0)).norm(), 0, 1e-9);
}

// Mean of the tetrahedra's mean ratio η = 12·(3V)^⅔/Σl² (1: regular, 0: flat).
double mean_quality(const FluidDomain& water)
{
  double sum = 0;
  for (const auto& t : water.mesh().tetrahedra) {
    const auto x = [&](int k) -> const Eigen::Vector3d& { return water.nodes().position[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])]; };
    const double volume = (x(1) - x(0)).cross(x(2) - x(0)).dot(x(3) - x(0)) / 6;
    double edges = 0;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) edges += (x(a) - x(b)).squaredNorm();
    sum += 12 * std::cbrt(9 * volume * volume) / edges;
  }
  return sum / static_cast<double>(water.mesh().tetrahedra.size());
}

TEST(FluidDomain, SmoothingImprovesTheMeshAndKeepsTheHydrostaticStateExact)
{
  // The water box at rest with its interior nodes pushed off the lattice by
  // up to 0.15·h (a fixed pattern): smoothing moves each half-way to its
  // neighbours' mean every step, which evens the tetrahedra out, and the
  // fields interpolated there stay what they were, since P1 holds the
  // linear hydrostatic pressure and the zero velocity exactly. The
  // tetrahedra of wall nodes only are kept (a box of plane walls, as
  // scenes have it).
  FluidNodes nodes = water_box();
  const std::size_t count = nodes.size();
  testing::FluidLattice lattice({6, 6, 6}, 0.02);
  for (std::size_t a = 0; a < count; ++a) {
    if (nodes.wall[a] || lattice.at(a).k == 5) continue;
    nodes.position[a] += 0.15 * 0.02 * Eigen::Vector3d(std::sin(1.7 * a), std::sin(2.3 * a + 1), std::sin(3.1 * a + 2));
  }
  FluidDomainSettings settings;
  settings.smoothing = 0.5;
  settings.drop_wall_tetrahedra = false;
  settings.refine_volume = 4;  // the jittered lattice's Delaunay has larger tetrahedra than the lattice's h³/6; refining is not tested here
  FluidDomain water(std::move(nodes), std::vector<double>(count, 0.02), Fluid::newtonian(1000.0, 1.052e-3), settings);
  const double before = mean_quality(water), volume = water.volume();
  for (int s = 0; s < 5; ++s) water.advance(1e-3, Eigen::Vector3d(0, 0, -9.81));
  ASSERT_EQ(water.nodes().size(), count) << "no node merged or added";
  const double after = mean_quality(water);
  std::printf("mean tetrahedron quality %.3f before, %.3f after 5 smoothed steps; %d meshes\n", before, after, water.remeshes());
  // Without smoothing nothing moves and the quality stays exactly as it
  // is, so any rise is the smoothing's; at least 0.02 (3% of it), so that a
  // smoothing that barely acts fails.
  EXPECT_GT(after, before + 0.02);
  // Interior moves keep the boundary, so the volume (round-off only).
  EXPECT_NEAR(water.volume(), volume, 1e-12 * volume);
  for (std::size_t a = 0; a < count; ++a) {
    // Round-off of the solves (see above): 1e-9 Pa of 981, 1e-12 m/s.
    EXPECT_NEAR(water.nodes().pressure[a], 1000.0 * 9.81 * (0.1 - water.nodes().position[a].z()), 1e-9) << a;
    EXPECT_LT(water.nodes().velocity[a].norm(), 1e-12) << a;
  }
}

// A collapsing water column (the dam break's, a = 5.715 cm), in a box of
// free-slip walls, stepped to `end` (s); the free
// surface's p = 0 held at its nodes unless surface_distance > 0
// (FluidDomainSettings::free_surface_distance).
struct CollapsingColumn {
  double largest_volume_change = 0;
  std::vector<double> time, height;  // s, m: the highest fluid node on the back wall x = 0
};

constexpr double column_width = 0.05715;  // a, m (Martin & Moyce's 2.25 in)

// With `as_the_scene`: smoothing 0.3, the drift given back over 10 steps
// and the step min(1 ms, half the convective limit), as the scene and the
// dam-break study run; else no smoothing, the drift given back every step
// and steps of 0.8 ms. `cells` across the column.
CollapsingColumn collapse_column(bool corrected, double surface_distance, double end, bool as_the_scene = false, int cells = 8)
{
  const double a = column_width, h = a / cells;
  FluidNodes nodes = fluid_box_nodes(Eigen::Vector3d::Zero(), Eigen::Vector3d(a, 2 * h, 2 * a), h, Eigen::Vector3d::Zero());
  FluidDomainSettings settings;
  settings.drop_wall_tetrahedra = false;
  settings.volume_correction = corrected;
  settings.volume_relaxation = as_the_scene ? 10 : 1;  // 1: each step gives back all of the drift so far
  settings.smoothing = as_the_scene ? 0.3 : 0;
  settings.free_surface_distance = surface_distance;
  const Eigen::Vector3d upper(5 * a, 2 * h, 3 * a);
  settings.walls = box_walls(Eigen::Vector3d::Zero(), upper, true);
  const std::size_t count = nodes.size();
  FluidDomain water(std::move(nodes), std::vector<double>(count, h), Fluid::newtonian(1000.0, 1.052e-3), settings);
  const double start = water.volume();
  CollapsingColumn column;
  double dt = 8e-4, t = 0, dt_next = 0;
  for (int s = 1; t < end - 1e-12; ++s) {
    if (as_the_scene) dt = std::min(1e-3, 0.5 * (s == 1 ? water.limits().stable_step() : dt_next));
    const FluidDomainReport report = water.advance(dt, Eigen::Vector3d(0, 0, -9.81));
    t += dt;
    dt_next = report.step.stable_step();
    column.largest_volume_change = std::max(column.largest_volume_change, std::abs(report.volume / start - 1));
    double top = 0;  // nodes that reach the wall are kept on it: within a hundredth of a spacing
    for (std::size_t n = 0; n < water.nodes().size(); ++n)
      if (water.mesh().in_fluid[n] && water.nodes().position[n].x() < 0.01 * h) top = std::max(top, water.nodes().position[n].z());
    column.time.push_back(t);
    column.height.push_back(top);
  }
  return column;
}

double column_volume_drift(bool corrected, double surface_distance = 0) { return collapse_column(corrected, surface_distance, 0.08).largest_volume_change; }

TEST(FluidDomain, VolumeCorrectionHoldsTheVolumeOfACollapsingColumn)
{
  // Water is incompressible: the column's volume must stay what it was.
  // Without the correction the free surface lets it go (docs/pfem.md: 4.0%
  // here by T = 1.5, 14% before the remeshes kept their domain); with it,
  // what is left is the second-order terms of the step's motion and what a
  // remesh still drops (the tetrahedra outside the domain before, or too
  // long or flat for it), given back by the next step: below the issue's
  // 0.5% (measured 0.12%; 0.74% before).
  const double free = column_volume_drift(false), held = column_volume_drift(true);
  std::printf("largest volume change to T = 1.5: %.3g%% without the correction, %.3g%% with it\n", 100 * free, 100 * held);
  EXPECT_LT(held, 0.005);
  // 5×: the correction removes at least four fifths of the drift the
  // uncorrected run has; measured 4.0% against 0.12% (above, docs/pfem.md),
  // about 33×, so 5 is a wide margin that still fails if the correction
  // stops acting.
  EXPECT_GT(free, 5 * held) << "the correction, not the flow, holds the volume";
}

TEST(FluidDomain, WeakFreeSurfaceLosesLessThanHalfTheVolumeTheHeldOneLoses)
{
  // Water is incompressible. Held at p = 0, the free-surface nodes have no
  // continuity equation and the surface layer lets volume go; the weak
  // condition keeps every node's equation, so only the remeshing's loss (the
  // alpha shape's, and merging's) and the splitting's remain. Bounds: with p
  // held, 65% of the loss was in the steps and 75% of that at the held rows
  // (docs/pfem.md: about half of the whole), which the weak condition
  // removes, and fewer nodes then crowd into close pairs for the remeshes to
  // merge: below half; 2% makes sure the held loss is there to remove
  // (measured 3.97% held, 1.39% weak; 14.2% and 6.7% before the remeshes
  // kept their domain and with it most of their loss).
  const double held = column_volume_drift(false, 0), weak = column_volume_drift(false, 0.5);
  std::printf("largest volume change to T = 1.5: %.3g%% with p held on the free surface, %.3g%% with the weak condition\n", 100 * held,
              100 * weak);
  EXPECT_GT(held, 0.02) << "the held surface's loss, which the weak condition is to remove, is there";
  EXPECT_LT(weak, 0.5 * held);
}

TEST(FluidDomain, CollapsingColumnWithItsVolumeHeldFollowsMartinAndMoyce)
{
  // VALIDATION.md §5: the residual column H = h/(2a) at the back wall of a
  // column a wide and 2a high released at t = 0, against τ = t·√(g/a)
  // (the time origin the release, no shift). The weak free surface and the
  // volume correction with the scene's smoothing and step rule, at a/20 (as
  // bench/accuracy/dam_break_study 20 --volume-correction). Bound 5%, the
  // issue's for the dam break (docs/pfem.md: 6.3%, 3.6% and 2.1% at a/10,
  // a/20 and a/30; a/8 is too coarse, 11% at τ = 2). Not a/10: there the
  // highest node on the wall, late in the collapse, turns on round-off (the
  // two pressure solvers, each to a relative residual of 1e-10, gave +2.0%
  // and +7.4% at τ = 2), while at a/20 they agree within 0.4%. The surge front of the
  // same runs is 10–25% ahead of the experiment and is not asserted (not
  // met, docs/pfem.md).
  const std::vector<double> tau{0.56, 0.77, 0.93, 1.08, 1.28, 1.46, 1.66, 1.84, 2.00};
  const std::vector<double> height{0.94, 0.89, 0.83, 0.78, 0.72, 0.67, 0.61, 0.56, 0.50};
  const double a = column_width, scale = std::sqrt(9.81 / a);  // τ = t·scale
  const CollapsingColumn column = collapse_column(true, 0.5, tau.back() / scale, true, 20);
  // The correction gives the drift back over 10 steps, and the remeshes,
  // keeping the domain they had, now drop little (docs/pfem.md: 0.01% of
  // the volume over 353 remeshes at a/20, against 12% with the α test
  // alone): the 0.5% (measured 0.11%; 0.70% before).
  EXPECT_LT(column.largest_volume_change, 0.005);
  for (std::size_t q = 0; q < tau.size(); ++q) {
    const double t = tau[q] / scale;
    std::size_t s = 1;
    while (s + 1 < column.time.size() && column.time[s] < t) ++s;
    const double w = (t - column.time[s - 1]) / (column.time[s] - column.time[s - 1]);
    const double H = ((1 - w) * column.height[s - 1] + w * column.height[s]) / (2 * a);
    std::printf("tau %.2f: H = %.3f, Martin & Moyce %.2f (%+.1f%%)\n", tau[q], H, height[q], 100 * (H / height[q] - 1));
    EXPECT_NEAR(H, height[q], 0.05 * height[q]) << "tau = " << tau[q];
  }
}

TEST(FluidDomain, NodesCloserThanTheMergeDistanceAreMerged)
{
  // One interior node moved to 0.2·h of its neighbour (the merge distance is
  // 0.3·h), and another to 0.2·h of a wall node: the first meshing finds both
  // close pairs (nearest neighbours are Delaunay edges), removes one node of
  // each and meshes again; the wall node of a close wall–interior pair is
  // the one kept.
  FluidNodes nodes = water_box();
  const std::size_t count = nodes.size();
  testing::FluidLattice lattice({6, 6, 6}, 0.02);
  const std::size_t interior = lattice.index(2, 2, 2), next_to_wall = lattice.index(1, 2, 3);
  nodes.position[interior] += Eigen::Vector3d(0.8 * 0.02, 0, 0);  // 0.2·h from node (3, 2, 2)
  nodes.position[next_to_wall] -= Eigen::Vector3d(0.8 * 0.02, 0, 0);  // 0.2·h from the wall node (0, 2, 3)
  const Eigen::Vector3d wall_node = nodes.position[lattice.index(0, 2, 3)];
  FluidDomain water(std::move(nodes), std::vector<double>(count, 0.02), Fluid::newtonian(1000.0, 1.052e-3));
  EXPECT_EQ(water.removed_nodes(), 2);
  EXPECT_EQ(water.nodes().size(), count - 2);
  EXPECT_EQ(water.remeshes(), 1);
  bool wall_kept = false;
  for (std::size_t a = 0; a < water.nodes().size(); ++a)
    // The kept node is the wall node itself, not moved (1e-12 m: any
    // round-off of a copy, far below the 0.02 m spacing).
    wall_kept = wall_kept || (water.nodes().wall[a] && (water.nodes().position[a] - wall_node).norm() < 1e-12);
  EXPECT_TRUE(wall_kept);
}

}  // namespace
}  // namespace millsim::pfem
