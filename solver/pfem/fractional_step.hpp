#pragma once
// One step of the PFEM fluid (paper Sec. 3.2, Eq. 9–10) on a fixed mesh of
// the current nodes: the incremental fractional step (pressure correction of
// Goda 1979 / van Kan 1986) in ALE form. Nodes move with the fluid
// (Lagrangian, no convective term) unless marked fixed (Eulerian: channels,
// inflow and outflow sections), where the convective velocity c = u − u_mesh
// = u brings in the convective term of Eq. 10:
//
//   1. predictor   ρ·M_L·(u* − uⁿ)/Δt = −∫μ·∇u*:∇N_a dV − ∫μ·(∇uⁿ)ᵀ·∇N_a dV − ρ·∫N_a (c·∇)uⁿ dV − ∫N_a ∇pⁿ dV + M_L·(ρ·g + f)
//   2. pressure    K·δp = −(ρ/Δt)·∫N_a ∇·u* dV,  δp = 0 where p is held;  pⁿ⁺¹ = pⁿ + δp
//   3. correction  uⁿ⁺¹ = u* − (Δt/ρ)·M_L⁻¹·∫N_a ∇δp dV
//   4. motion      xⁿ⁺¹ = xⁿ + Δt·uⁿ⁺¹ (nodes not fixed)
//
// with the viscous stress σ' = μ(γ̇)·(∇u + ∇uᵀ) split into an implicit
// half μ·∇u and an explicit half μ·(∇u)ᵀ, μ per tetrahedron from the shear
// rate γ̇ = √(2·D:D) of uⁿ (paper Eq. 13 for the Cross slurry); K
// the P1 Laplacian; M_L the lumped mass (V/4 per node and tetrahedron); the
// convective term with the consistent P1 mass (∫N_a N_b = V·(1 + δ_ab)/20)
// and the element's constant ∇u, stabilised by orthogonal sub-scales
// (stabilise_convection; see docs/pfem.md).
//
// Carrying pⁿ in the predictor keeps a fluid at rest exactly at rest once p
// is hydrostatic (the non-incremental scheme, pressure from zero each step,
// leaves an O(Δt) splitting error in both p and u near no-slip walls). The
// equal-order P1 pair is stabilised by orthogonal sub-scales in the pressure
// equation (see fractional_step.cpp): the incremental scheme's own
// stabilisation (K against the discrete div·grad) vanishes at steady state.
//
// Boundaries, per node:
//   wall     the velocity is prescribed (no slip: the wall's velocity; an
//            inflow patch: the inflow velocity); ∂p/∂n natural.
//   slip     free slip on a wall of the given normal: u·n = 0, tangential
//            traction free; ∂p/∂n natural.
//   outflow  p = 0 held, and the do-nothing condition μ·∂u/∂n − p·n = 0 on
//            its faces (the boundary term ∫N_a μ·(∇u)ᵀ·n dA is added, so that
//            a fully developed flow leaves unchanged).
//   free surface: the nodes (not on walls) of the alpha shape's boundary
//            faces that lie on no wall and no slip plane; p = 0 held, or
//            weakly (set_free_surface_distance), traction free.
// A piece of fluid with no held node (a full, closed container) has one of
// its nodes held at p = 0 as the gauge.
// A wall node may carry a slip normal too, so that the faces of a slip
// plane that reach the wall count as the plane's.
// Nodes in no tetrahedron (spray, droplets) fly freely under gravity.

#include "fluid.hpp"
#include "p1_tetrahedron.hpp"
#include "laplace_system.hpp"

#include "geometry/alpha_mesh.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace millsim::pfem {

struct FluidNodes {
  std::vector<Eigen::Vector3d> position;       // m
  std::vector<Eigen::Vector3d> velocity;       // m/s
  std::vector<double> pressure;                // Pa (carried between steps; empty: in balance with the body forces)
  std::vector<char> wall;                      // 1: the velocity is prescribed (no-slip wall, inflow)
  std::vector<Eigen::Vector3d> wall_velocity;  // m/s, of wall nodes (empty: walls at rest)
  std::vector<Eigen::Vector3d> volume_force;   // N/m³ on the fluid (e.g. the beads' drag reaction; empty: none)
  std::vector<char> fixed;                     // 1: the node stays in place (Eulerian); empty: all move with the fluid
  std::vector<Eigen::Vector3d> slip_normal;    // unit normal of a free-slip wall (zero: none); empty: none
  std::vector<Eigen::Vector3d> second_slip_normal;  // of a second slip wall meeting the first at the node (zero: none); empty: none
  std::vector<char> outflow;                   // 1: p = 0 held, do-nothing faces; empty: none
  std::size_t size() const { return position.size(); }
};

struct FluidStepReport {
  double max_speed = 0;                  // m/s, after the step
  double max_shear_rate = 0;             // 1/s, of uⁿ over the tetrahedra
  double min_viscosity = 0, max_viscosity = 0;  // Pa·s, over the tetrahedra
  // Stability limit of the explicit terms for the next step, from the state
  // after this one (the viscosities of this one's start): Δt ≤
  // l_e/max|u| per tetrahedron (a node moves less than the shortest edge
  // l_e: the altitudes of Delaunay's slivers would be far too strict), and
  // on Eulerian tetrahedra also Δt ≤ 2·ν_e/|c|² + 2·ρ·τ_e (forward Euler
  // on the stabilised convection: about h/|c| at high cell Péclet numbers).
  // The viscosity is implicit (no limit of its own).
  double convective_limit_s = 0;
  double assemble_s = 0, factorise_s = 0, solve_s = 0;
  // m³/s the volume correction added to dV/dt (0 without one).
  double volume_correction_rate = 0;
  double stable_step() const { return convective_limit_s; }
};

// A step that produced a non-finite velocity or pressure.
class FluidDivergence : public std::runtime_error {
public:
  FluidDivergence(std::size_t node, const std::string& cause);
  std::size_t node() const { return node_; }

private:
  std::size_t node_;
};

class FractionalStep {
public:
  // pressure: how the pressure Poisson equation is solved (the viscous
  // predictor always uses conjugate gradients); bench_fluid_step times both.
  explicit FractionalStep(LinearSolver pressure = LinearSolver::multigrid) : poisson_(pressure) {}

  // Throws std::invalid_argument for per-node arrays of the wrong size,
  // FluidDivergence when the step leaves a non-finite value.
  FluidStepReport advance(FluidNodes& nodes, const geometry::AlphaMesh& mesh, const Fluid& fluid, const Eigen::Vector3d& gravity, double dt);

  // The stability limits (and shear rates and viscosities) of the state as
  // it is, without stepping: what to choose the first step by.
  FluidStepReport limits(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, const Fluid& fluid);

  // Per node, where the last step held p (the free surface, outflow
  // sections and gauge nodes).
  const std::vector<char>& held() const { return held_; }

  // Per node, of the last step (N): on wall nodes, the part of the force
  // the fluid puts on the wall that its stress does not give (wall_load):
  // the explicit convection into the node's share of the fluid, with its
  // stabilisation, less the rate of change of that share's momentum,
  // ρ·M_L·(uⁿ⁺¹ − uⁿ)/Δt (a wall speeding up); 0 elsewhere. With them the
  // wall reactions are the predictor's rows at the wall nodes, and the
  // walls' loads balance the fluid's momentum discretely. Empty before
  // the first step.
  const std::vector<Eigen::Vector3d>& wall_momentum() const { return wall_momentum_; }

  // Global volume correction (empty: none): after the pressure correction,
  // every free-surface node's velocity gets one common λ along its surface
  // normal so that the volume rate of the step's motion (the P1 flux
  // through the boundary) is this, m³/s. The free surface, which has no
  // continuity equation where p is held, otherwise lets volume go (see
  // docs/pfem.md).
  void set_volume_rate_target(std::optional<double> rate) { volume_rate_target_ = rate; }

  // How the free surface's p = 0 enters the pressure step. 0 (the default):
  // held at the free-surface nodes, whose continuity equations then drop
  // out, and with them the surface layer's volume. d > 0 (weak): pⁿ = 0
  // there in the predictor, but the increment δp is an unknown at every
  // node, closed on the free surface by the Robin condition
  // ∂δp/∂n = −δp/(d·h_f) (δp falls linearly to zero d·h_f beyond the
  // surface nodes, h_f the face's mean edge), so that every node keeps its
  // continuity equation. A fluid at rest stays exactly hydrostatic
  // (δp = 0); the surface carries the one-step pressure δp = O(Δt).
  void set_free_surface_distance(double d) { free_surface_distance_ = d; }

private:
  void check_sizes(const FluidNodes& nodes, const geometry::AlphaMesh& mesh) const;
  void compute_elements(const FluidNodes& nodes, const geometry::AlphaMesh& mesh);
  // The explicit forces of the predictor (viscous, convective, do-nothing
  // outflow faces) into forces_, the lumped mass, and the element
  // viscosities into viscosity_ and report.
  void explicit_terms(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, const Fluid& fluid, double dt, FluidStepReport& report);
  void stabilise_convection(const geometry::AlphaMesh& mesh, double rho, double dt);
  double convective_limit(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, double density) const;
  double correct_volume_rate(FluidNodes& nodes, const geometry::AlphaMesh& mesh, double target);
  void nodal_pressure_forces(const std::vector<std::array<int, 4>>& tetrahedra, const std::vector<double>& p);

  LaplaceSystem poisson_;  // keeps its symbolic analysis between steps on one mesh
  LaplaceSystem viscous_{LinearSolver::conjugate_gradients};  // the implicit viscous predictor: diagonally dominant
  // Scratch, kept between steps so that a step allocates nothing once sized.
  std::vector<P1Tetrahedron> elements_;
  std::vector<char> held_, surface_, held_or_surface_;  // p held; on the free surface; either
  // The gauge nodes of the last step, and the mesh and flags they were found
  // on: the connectivity walk is redone only when either changes.
  std::vector<std::array<int, 4>> gauge_tetrahedra_;
  std::vector<char> gauge_flags_;
  std::vector<int> gauge_nodes_;
  std::vector<double> surface_robin_;   // per node, the lumped Robin term of the weak free surface, m
  std::vector<double> node_weight_;     // per node, Σ of its tetrahedra's pressure weights (weak surface)
  std::vector<int> node_tetrahedra_;    // per node, how many tetrahedra it is in (weak surface)
  std::vector<double> lumped_, rhs_, held_values_, guess_;
  std::vector<double> viscosity_, convective_speed_, weights_;  // per tetrahedron
  std::vector<Eigen::Vector3d> forces_, pressure_forces_, predicted_, projection_, surface_weight_;
  std::vector<Eigen::Vector3d> convection_, wall_momentum_;  // per node: the explicit convection and its stabilisation (N); wall_momentum()
  std::vector<Eigen::Vector3d> convective_mean_, convective_rate_,
      convective_projection_;  // c̄ and (c̄·∇)u per tetrahedron (none without fixed nodes), Π_c per node
  std::optional<double> volume_rate_target_;
  double free_surface_distance_ = 0;
};

// FluidStepReport::convective_limit_s of the state as it is on a mesh of
// it (e.g. a new one, after remeshing), s.
double convective_limit(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, const Fluid& fluid);

// Per tetrahedron of the mesh, for the velocities as they are: the shear
// rate γ̇ = √(2·D:D) (1/s) and the fluid's viscosity at it (Pa·s).
struct ElementRates {
  std::vector<double> shear_rate, viscosity;
};
ElementRates element_rates(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, const Fluid& fluid);

// The viscous dissipation ∫2μ·D:D dV = Σ_e V_e·μ_e·γ̇_e² of the velocities
// as they are, W: what a steady, resolved flow turns the drive's power
// into (the stabilisation dissipates the rest where the mesh is coarse).
double viscous_dissipation(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, const Fluid& fluid);

// Volumetric flow rate (m³/s) out through the boundary faces with a
// flagged node (P1: the face's mean velocity times its outward area
// vector; the faces at the rim of a flagged patch reach its unflagged wall
// nodes, at rest or sliding along the wall); negative for inflow.
double boundary_flow_rate(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, const std::vector<char>& flagged);

}  // namespace millsim::pfem
