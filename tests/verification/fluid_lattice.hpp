#pragma once
// Fluid nodes on a cubic lattice for the PFEM verification tests: node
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

}  // namespace millsim::pfem::testing
