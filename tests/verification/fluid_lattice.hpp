#pragma once
// Fluid nodes on a cubic lattice for the PFEM verification tests and
// accuracy studies: node
// (i, j, k) at h·(i, j, k), at rest, no boundary flags; the tests mark walls,
// slip planes and outflow sections by position.

#include "solver/pfem/fractional_step.hpp"

#include <array>

namespace millsim::pfem::testing {

struct LatticeNode {
  int i, j, k;
};

class FluidLattice {
public:
  FluidLattice(std::array<int, 3> counts, double spacing) : counts_(counts), spacing_(spacing)
  {
    for (int k = 0; k < counts[2]; ++k)
      for (int j = 0; j < counts[1]; ++j)
        for (int i = 0; i < counts[0]; ++i) {
          nodes.position.push_back(spacing * Eigen::Vector3d(i, j, k));
          nodes.velocity.push_back(Eigen::Vector3d::Zero());
          nodes.wall.push_back(0);
        }
  }
  std::size_t index(int i, int j, int k) const
  {
    return static_cast<std::size_t>((k * counts_[1] + j) * counts_[0] + i);
  }
  LatticeNode at(std::size_t a) const
  {
    const int n = static_cast<int>(a);
    return {n % counts_[0], (n / counts_[0]) % counts_[1], n / (counts_[0] * counts_[1])};
  }
  const std::array<int, 3>& counts() const { return counts_; }
  double spacing() const { return spacing_; }

  FluidNodes nodes;

private:
  std::array<int, 3> counts_;
  double spacing_;
};

// Channels between plates y = 0 and y = cells_across·h (no slip) with
// free-slip planes z = 0 and z = 2h (three layers), so the flow is plane;
// every node fixed (Eulerian).
// The lattice with its plates (no slip) and free-slip side planes marked.
inline FluidLattice plane_channel(int cells_along, int cells_across, double spacing)
{
  FluidLattice lattice({cells_along + 1, cells_across + 1, 3}, spacing);
  FluidNodes& nodes = lattice.nodes;
  nodes.fixed.assign(nodes.size(), 1);
  nodes.slip_normal.assign(nodes.size(), Eigen::Vector3d::Zero());
  nodes.outflow.assign(nodes.size(), 0);
  nodes.wall_velocity.assign(nodes.size(), Eigen::Vector3d::Zero());
  for (std::size_t a = 0; a < nodes.size(); ++a) {
    const auto at = lattice.at(a);
    nodes.wall[a] = at.j == 0 || at.j == cells_across;
    if (at.k == 0 || at.k == lattice.counts()[2] - 1) nodes.slip_normal[a] = Eigen::Vector3d::UnitZ();
  }
  return lattice;
}

// The channel 2 cells long with both ends open (p = 0, do-nothing), driven
// by a volume force along x: the developed flow is the steady state
// everywhere, so no entrance length is needed.
inline FluidLattice driven_channel(int cells_across, double spacing, double force)
{
  FluidLattice lattice = plane_channel(2, cells_across, spacing);
  FluidNodes& nodes = lattice.nodes;
  nodes.volume_force.assign(nodes.size(), Eigen::Vector3d(force, 0, 0));
  for (std::size_t a = 0; a < nodes.size(); ++a) nodes.outflow[a] = lattice.at(a).i == 0 || lattice.at(a).i == 2;
  return lattice;
}

}  // namespace millsim::pfem::testing
