#pragma once
// One step of the PFEM fluid (paper Sec. 3.2, Eq. 9–10) on a fixed mesh of
// the current nodes: the incremental fractional step (pressure correction of
// Goda 1979 / van Kan 1986) in Lagrangian form (the nodes move with the
// fluid, so there is no convective term):
//
//   1. predictor   ρ·M_L·(u* − uⁿ)/Δt = −μ·K·uⁿ − ∫N_a ∇pⁿ dV + M_L·(ρ·g + f)   (explicit viscosity)
//   2. pressure    K·δp = −(ρ/Δt)·∫N_a ∇·u* dV,  δp = 0 at free-surface nodes;  pⁿ⁺¹ = pⁿ + δp
//   3. correction  uⁿ⁺¹ = u* − (Δt/ρ)·M_L⁻¹·∫N_a ∇δp dV
//   4. motion      xⁿ⁺¹ = xⁿ + Δt·uⁿ⁺¹
//
// Carrying pⁿ in the predictor keeps a fluid at rest exactly at rest once p
// is hydrostatic (the non-incremental scheme, pressure from zero each step,
// leaves an O(Δt) splitting error in both p and u near no-slip walls).
// with K the P1 Laplacian, M_L the lumped mass (V/4 per node and
// tetrahedron) and μ·∇²u for the viscous term (constant viscosity). Wall
// nodes carry the wall's velocity (no slip), which also makes ∂p/∂n = 0
// there the right pressure condition. The mismatch of K and the discrete
// div·grad stabilises the equal-order P1 pair by an amount that shrinks with
// Δt; finite-calculus stabilisation comes with the full solver.
// Nodes in no tetrahedron (spray, droplets) fly freely under gravity.

#include "pressure_poisson.hpp"

#include "geometry/alpha_mesh.hpp"

#include <Eigen/Core>

#include <vector>

namespace millsim::pfem {

struct FluidNodes {
  std::vector<Eigen::Vector3d> position;      // m
  std::vector<Eigen::Vector3d> velocity;      // m/s
  std::vector<double> pressure;               // Pa (carried between steps; empty: in balance with the body forces)
  std::vector<char> wall;                     // 1: on a no-slip wall
  std::vector<Eigen::Vector3d> wall_velocity;  // m/s, of wall nodes (empty: walls at rest)
  std::vector<Eigen::Vector3d> volume_force;   // N/m³ on the fluid (e.g. the beads' drag reaction; empty: none)
  std::size_t size() const { return position.size(); }
};

struct NewtonianFluid {
  double density;    // kg/m³
  double viscosity;  // Pa·s
};

struct FluidStepReport {
  double max_speed = 0;           // m/s, after the step
  double assemble_s = 0, factorise_s = 0, solve_s = 0;
};

class FractionalStep {
public:
  FluidStepReport advance(FluidNodes& nodes, const geometry::AlphaMesh& mesh, const NewtonianFluid& fluid, const Eigen::Vector3d& gravity,
                          double dt);

private:
  PressurePoisson poisson_;  // keeps its symbolic analysis between steps on one mesh
};

}  // namespace millsim::pfem
