// A column of water at rest in a box open at the top (the first
// check): the initial pressure in balance with gravity and the fractional
// step after it must hold the water at rest with p = ρ·g·(H − z).

#include "fluid_lattice.hpp"

#include "geometry/alpha_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace millsim::pfem {
namespace {

TEST(Hydrostatic, WaterColumnStaysAtRestWithHydrostaticPressure)
{
  // 10 × 10 cm, 20 cm of water (PARAMETERS.md: ρ 1000 kg/m³, μ 1.052e-3 Pa·s),
  // nodes every 2 cm; walls on the sides and the floor.
  const double h = 0.02, side = 0.1, height = 0.2, g = 9.81;
  const Fluid water = Fluid::newtonian(1000.0, 1.052e-3);
  const int nx = static_cast<int>(std::lround(side / h)) + 1, nz = static_cast<int>(std::lround(height / h)) + 1;
  testing::FluidLattice lattice({nx, nx, nz}, h);
  FluidNodes& nodes = lattice.nodes;
  for (std::size_t a = 0; a < nodes.size(); ++a) {
    const auto at = lattice.at(a);
    nodes.wall[a] = at.i == 0 || at.j == 0 || at.i == nx - 1 || at.j == nx - 1 || at.k == 0;
  }
  const geometry::AlphaMesh mesh = geometry::alpha_mesh(nodes.position, std::vector<double>(nodes.size(), h), 1.2);
  FractionalStep step;
  const double dt = 1e-3;  // s
  double max_speed = 0;
  for (int s = 0; s < 200; ++s) max_speed = std::max(max_speed, step.advance(nodes, mesh, water, Eigen::Vector3d(0, 0, -g), dt).max_speed);
  double worst = 0;
  for (std::size_t a = 0; a < nodes.size(); ++a)
    worst = std::max(worst, std::abs(nodes.pressure[a] - water.density * g * (height - nodes.position[a].z())));
  std::printf("after 0.2 s: max |p − ρg(H − z)| = %.4g Pa (%.3g%% of ρgH), max speed %.3g m/s\n", worst,
              100 * worst / (water.density * g * height), max_speed);
  // The issue asks for 1%; P1 holds the linear hydrostatic field exactly, so
  // only round-off remains: 1e-9 Pa is 5e-13 of ρ·g·H, a few thousand ulps.
  EXPECT_LT(worst, 1e-9);
  // Spurious velocities: round-off of the balance ∇p = ρ·g over 200 steps,
  // a few ulps of g·Δt = 1e-2 m/s each: 1e-12 m/s.
  EXPECT_LT(max_speed, 1e-12);
}

}  // namespace
}  // namespace millsim::pfem
