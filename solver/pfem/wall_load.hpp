#pragma once
// The force and torque the fluid exerts on a wall (the rotating agitator's
// share of the drive torque, issue 6; paper Sec. 3.4), from the consistent
// reaction of the P1 momentum equation at the wall's nodes, whose velocity
// is prescribed: the force node a needs to stay at its wall velocity,
//
//   F_a = −Σ_e V_e·σ_e·∇N_a + ∫ N_a·(ρ·g + f) dV,
//   σ_e = −p̄_e·I + μ_e·(∇u + ∇uᵀ)_e,
//
// p̄_e the mean of the element's nodal pressures (∫p·∇N_a = V·p̄·∇N_a for
// P1), μ_e at the element's shear rate. For a fluid at rest this is ∮
// p·N_a·n dA exactly (the hydrostatic load); the wall traction it sums is
// second-order accurate, where the traction of the wall's own elements
// (σ_e·n, the gradient of one element) is first order. The fluid's inertia
// at the wall nodes, ρ·∫N_a·Du/Dt, is added from the step when given
// (FractionalStep::wall_momentum: the momentum the wall nodes' share of
// the fluid gains, and what convection and its stabilisation bring into
// it). It matters where the flow is under-resolved: at the cell Reynolds
// numbers of water in the mill (10⁴) the stabilisation, not the viscosity,
// carries most of the momentum from the agitator into the fluid. Without
// it (a steady, resolved flow, e.g. Taylor–Couette) the load is the
// stress's alone.

#include "fractional_step.hpp"

#include <Eigen/Core>

#include <vector>

namespace millsim::pfem {

struct WallLoad {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // N, on the wall
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // N·m, about the reference point
};

// Summed over the nodes flagged in `part` (per node, 1: on that wall); the
// torque about `reference` (a point of the rotation axis, m). `momentum`:
// FractionalStep::wall_momentum() of the step that led to the state, or
// empty.
WallLoad wall_load(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, const Fluid& fluid, const Eigen::Vector3d& gravity,
                   const std::vector<char>& part, const Eigen::Vector3d& reference,
                   const std::vector<Eigen::Vector3d>& momentum = {});

}  // namespace millsim::pfem
