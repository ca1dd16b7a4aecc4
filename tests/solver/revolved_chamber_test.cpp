// The fluid nodes of a revolved chamber (solver/pfem/revolved_chamber): the
// simplified HIG5's dimensions (geometry/hig5_mill), two discs.

#include "solver/pfem/revolved_chamber.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

namespace millsim::pfem {
namespace {

const double pi = std::acos(-1.0);

RevolvedChamber two_disc_chamber()
{
  RevolvedChamber c;
  c.casing_radius = 0.075;
  c.shaft_radius = 0.02;
  c.height = 0.098;
  c.discs = {{0.02, 0.03, 0.06}, {0.059, 0.069, 0.06}};
  c.patch_centre = 0.0475;
  c.inlet_radius = c.outlet_radius = 0.01;
  return c;
}

TEST(RevolvedChamber, NodesLieInTheFluidAndOnTheirWalls)
{
  const RevolvedChamber c = two_disc_chamber();
  const ChamberFluid f = chamber_fluid(c, 0.005);
  // m: a node on a wall is there to the round-off of r·cos, r·sin and the
  // levels' sums (a few ulp of 0.1 m, 1e-17 m); one off a wall is a level's
  // gap (4.8 mm or more here) less its jitter (at most 1 mm) from it:
  // 1e-12 m tells the two apart by orders either way.
  const double eps = 1e-12;
  std::size_t agitator = 0, casing = 0, inlet = 0, outlet = 0;
  for (std::size_t a = 0; a < f.nodes.size(); ++a) {
    const Eigen::Vector3d& x = f.nodes.position[a];
    const double r = std::hypot(x.x(), x.y()), z = x.z();
    // The shaft starts at the lowest disc's bottom face (as geometry/hig5_mill): below it the fluid reaches the axis.
    const bool below_shaft = z <= c.discs.front().bottom + eps;
    ASSERT_TRUE((r >= c.shaft_radius - eps || below_shaft) && r <= c.casing_radius + eps && z >= -eps && z <= c.height + eps) << a;
    bool on_disc = false;
    for (const RevolvedDisc& d : c.discs) {
      EXPECT_FALSE(r < d.radius - eps && z > d.bottom + eps && z < d.top - eps) << "node " << a << " inside a disc";
      on_disc = on_disc || (r <= d.radius + eps && z >= d.bottom - eps && z <= d.top + eps);
    }
    EXPECT_EQ(f.agitator[a] != 0, on_disc || (r <= c.shaft_radius + eps && z >= c.discs.front().bottom - eps)) << a;
    const bool on_casing = !f.agitator[a] && (r >= c.casing_radius - eps || z <= eps || z >= c.height - eps);
    EXPECT_EQ(f.casing[a] || f.inlet[a] || f.outlet[a], on_casing) << a;
    if (f.inlet[a]) {
      EXPECT_LT(std::hypot(x.x() - c.patch_centre, x.y()), c.inlet_radius) << a;
    }
    if (f.outlet[a]) {
      EXPECT_LT(std::hypot(x.x() + c.patch_centre, x.y()), c.outlet_radius) << a;
    }
    EXPECT_EQ(f.nodes.wall[a] != 0, f.agitator[a] || f.casing[a] || f.inlet[a] || f.outlet[a]) << a;  // the patches' plugs are held too
    EXPECT_TRUE(f.nodes.fixed[a]);
    agitator += f.agitator[a];
    casing += f.casing[a];
    inlet += f.inlet[a];
    outlet += f.outlet[a];
  }
  EXPECT_GT(agitator, 0u);
  EXPECT_GT(casing, 0u);
  EXPECT_GT(inlet, 2u);
  EXPECT_GT(outlet, 2u);
}

TEST(RevolvedChamber, MeshFillsTheChamberAndTheInflowIsTheRate)
{
  // The fluid's volume: the annulus minus the discs, plus the column under
  // the lowest disc inside the shaft's radius. Bound 1%: each ring is
  // an inscribed polygon whose area falls short of its circle's by about
  // (2π/m)²/6 (m nodes around: 1.1% for the shaft's 25, 0.07% for the
  // casing's 94, which nearly cancel), plus the corners between the shaft
  // and the discs' faces, whose tetrahedra touch only agitator nodes and
  // are dropped with the discs' insides.
  const RevolvedChamber c = two_disc_chamber();
  const ChamberFluid f = chamber_fluid(c, 0.005);
  const double rate = 0.24 / 3600;
  const std::unique_ptr<FluidDomain> domain = chamber_domain(c, f, Fluid::newtonian(1000, 1e-3), rate);
  double expected = pi * (c.casing_radius * c.casing_radius - c.shaft_radius * c.shaft_radius) * c.height;
  for (const RevolvedDisc& d : c.discs)
    expected -= pi * (d.radius * d.radius - c.shaft_radius * c.shaft_radius) * (d.top - d.bottom);
  expected += pi * c.shaft_radius * c.shaft_radius * c.discs.front().bottom;
  const double volume = domain->volume();
  std::printf("%zu nodes, %zu tetrahedra, volume %.6g m³ against %.6g m³ (%+.3f%%)\n", f.nodes.size(), domain->mesh().tetrahedra.size(),
              volume, expected, 100 * (volume / expected - 1));
  EXPECT_NEAR(volume, expected, 0.01 * expected);

  // Inflow and outflow: the P1 flux in through the boundary (every face's
  // mean u·n, only the patches' nodes moving) is zero, the rate in through
  // the inlet and out through the outlet, to round-off; only the patches'
  // nodes move, up (into the chamber at the floor, out of it at the lid).
  double net = 0;
  const FluidNodes& n = domain->nodes();
  for (const auto& face : domain->mesh().boundary_faces) {
    const Eigen::Vector3d &x0 = n.position[face[0]], &x1 = n.position[face[1]], &x2 = n.position[face[2]];
    const Eigen::Vector3d outward_area = 0.5 * (x1 - x0).cross(x2 - x0);
    net += outward_area.dot(n.velocity[face[0]] + n.velocity[face[1]] + n.velocity[face[2]]) / 3;
  }
  EXPECT_NEAR(net, 0, 1e-12 * rate);
  EXPECT_NEAR(domain->inflow_rate(), rate, 1e-12 * rate);
  EXPECT_NEAR(domain->outflow_rate(), rate, 1e-12 * rate);
  for (std::size_t a = 0; a < n.size(); ++a) {
    EXPECT_EQ(n.velocity[a].squaredNorm() > 0, f.inlet[a] || f.outlet[a]) << a;
    EXPECT_GE(n.velocity[a].z(), 0) << a;
    EXPECT_TRUE(n.wall[a] || (!f.inlet[a] && !f.outlet[a])) << a;
  }
}

TEST(RevolvedChamber, TheAgitatorTurnsAboutTheChamberAxis)
{
  RevolvedChamber c = two_disc_chamber();
  c.base = Eigen::Vector3d(0.1, -0.2, 0.3);
  const ChamberFluid f = chamber_fluid(c, 0.005);
  const std::unique_ptr<FluidDomain> domain = chamber_domain(c, f, Fluid::newtonian(1000, 1e-3), 0);
  const double omega = 30;
  domain->set_agitator_speed(omega);
  const FluidNodes& n = domain->nodes();
  for (std::size_t a = 0; a < n.size(); ++a) {
    const Eigen::Vector3d r = n.position[a] - c.base;
    ASSERT_GE(r.z(), -1e-12) << a;  // the floor at the base (1e-12 m: the round-off of a node placed on it)
    // ω·ẑ × (x − base) on the agitator, at rest elsewhere (the inlet closed).
    const Eigen::Vector3d expected = f.agitator[a] ? Eigen::Vector3d(-omega * r.y(), omega * r.x(), 0) : Eigen::Vector3d::Zero();
    // The same product ω·ẑ × (x − base) formed again: a few ulp of
    // ω·r ≤ 2.3 m/s (4e-16 m/s); a turn about the origin instead of the base
    // would be off by ω·|base| ≈ 7 m/s.
    EXPECT_LT((n.wall_velocity[a] - expected).norm(), 1e-12) << a;
  }
}

TEST(RevolvedChamber, PartsThatDoNotFitAreRefusedByName)
{
  RevolvedChamber c = two_disc_chamber();
  c.discs[1].radius = 0.08;
  try {
    chamber_fluid(c, 0.005);
    FAIL() << "a disc wider than the casing was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("disc 2"), std::string::npos) << e.what();
  }
  c = two_disc_chamber();
  c.discs[1].bottom = 0.025;
  EXPECT_THROW(chamber_fluid(c, 0.005), std::invalid_argument);  // overlaps disc 1
  EXPECT_THROW(chamber_fluid(two_disc_chamber(), 0.0), std::invalid_argument);
  c = two_disc_chamber();
  c.inlet_radius = 0;  // no inlet: no inflow
  EXPECT_THROW(chamber_domain(c, chamber_fluid(c, 0.005), Fluid::newtonian(1000, 1e-3), 1e-5), std::invalid_argument);
}

}  // namespace
}  // namespace millsim::pfem
