#pragma once
// The symmetric positive definite P1 systems of the fractional step, on the
// fluid tetrahedra, solved by CHOLMOD or by conjugate gradients:
//
//   A_ab = Σ_e w_e·V_e·∇N_a·∇N_b + (s·m_a + d_a)·δ_ab,   m_a = Σ_e V_e/4 (lumped)
//
// (d_a: an optional per-node diagonal, the lumped Robin term of the weak
// free surface),
// the pressure Poisson equation (paper Eq. 9: s = 0, p = 0 held on the free
// surface and outflow, walls the natural Neumann boundary) and the implicit
// viscous predictor (w_e = μ_e, s = ρ/Δt, the wall nodes held at the wall's
// velocity, one component at a time).
//
// The matrix is summed into the pattern of the last assembly while the
// tetrahedra and held nodes are unchanged (between remeshes). CHOLMOD's
// symbolic analysis (fill-reducing ordering, elimination tree) depends
// only on the matrix pattern, so it is kept while the mesh connectivity and
// the held nodes stay the same (between remeshes) and redone after a change;
// each assembly refactorises numerically (the node positions move), unless
// the nodes, tetrahedra, held nodes, weights and shift are all unchanged
// since the last factorisation (a fixed, Eulerian mesh), when the factor is
// reused as is.

#include "p1_tetrahedron.hpp"

#include <Eigen/Core>

#include <array>
#include <memory>
#include <vector>

namespace millsim::pfem {

// One node of each connected piece of the tetrahedra that has no held
// node: with s = 0 the system of such a piece is singular (p fixed only up
// to a constant). Told from the connectivity, not from a pivot, which
// round-off can leave just positive.
std::vector<int> pieces_without_held_node(std::size_t node_count, const std::vector<std::array<int, 4>>& tetrahedra, const std::vector<char>& held);

// How the system is solved: a sparse Cholesky factorisation (CHOLMOD), or
// conjugate gradients (conjugate_gradients.hpp) to a relative residual of
// 1e-10 with a diagonal (Jacobi) preconditioner, which is far faster where the system is
// dominated by its diagonal, as the viscous predictor's ρ·M_L/Δt is, or with
// one V-cycle of algebraic multigrid (algebraic_multigrid.hpp), whose
// iterations barely grow with N, for the pressure Poisson equation. Both
// iterative ones fall back to CHOLMOD when they do not converge.
enum class LinearSolver { cholesky, conjugate_gradients, multigrid };

class LaplaceSystem {
public:
  explicit LaplaceSystem(LinearSolver solver = LinearSolver::cholesky);
  ~LaplaceSystem();
  LaplaceSystem(const LaplaceSystem&) = delete;
  LaplaceSystem& operator=(const LaplaceSystem&) = delete;

  // Assembles and factorises A. held: per node, 1 where the value is
  // prescribed. weights: per tetrahedron, w_e ≥ 0 (empty: 1). Nodes in no
  // tetrahedron carry no unknown. Throws std::runtime_error when A is
  // singular: with s = 0, a fluid region with no held node (a closed box full
  // of fluid with no free surface and no outflow fixes p only up to a
  // constant).
  // diagonal: per node, added to A_aa (empty: none; a Robin boundary term,
  // lumped); a piece with such a node is not singular.
  // elements: per tetrahedron, its P1 volume and gradients at `nodes`, where
  // the caller has them already (empty: computed here).
  void assemble(const std::vector<Eigen::Vector3d>& nodes, const std::vector<std::array<int, 4>>& tetrahedra,
                const std::vector<char>& held, const std::vector<double>& weights = {}, double mass_shift = 0,
                const std::vector<double>& diagonal = {}, const std::vector<P1Tetrahedron>& elements = {});

  // x with A·x = rhs at the unknown nodes (rhs per node, in the units of
  // A·x; entries of held and mesh-free nodes are ignored) and x =
  // held_values at the held nodes (per node; empty: 0), 0 at mesh-free ones.
  // guess: per node, where conjugate gradients start (empty: 0; the
  // Cholesky solve ignores it). Conjugate gradients that do not converge
  // within twice the unknowns' iterations (the multigrid's: 200 up to 1e5
  // unknowns) fall back to CHOLMOD for this matrix (counted in
  // last_timings().fallbacks); a multigrid that stalls with a hierarchy
  // built for this matrix leaves the next 50 assemblies to CHOLMOD too.
  std::vector<double> solve(const std::vector<double>& rhs, const std::vector<double>& held_values = {},
                            const std::vector<double>& guess = {});

  // Conjugate gradients' iteration limit (default: as for solve()).
  void set_iteration_limit(int iterations);

  int unknowns() const { return static_cast<int>(unknown_node_.size()); }
  int analyses() const { return analyses_; }            // symbolic analyses so far
  int factorisations() const { return factorisations_; }  // numerical factorisations so far
  int multigrid_builds() const { return multigrid_builds_; }  // multigrid hierarchies built so far

  struct Timings {
    double assemble_s = 0, analyse_s = 0, factorise_s = 0;
    mutable double solve_s = 0;        // of the solves since the assembly
    mutable long long iterations = 0;  // conjugate-gradient iterations of those solves
    int fallbacks = 0;                 // solves that fell back to CHOLMOD
  };
  const Timings& last_timings() const { return timings_; }

private:
  void factorise_cholesky(bool same_structure);

  struct Cholmod;
  struct Sparse;
  LinearSolver solver_;
  std::unique_ptr<Cholmod> cholmod_;
  std::unique_ptr<Sparse> sparse_;  // the assembled matrix, and the conjugate-gradient solver
  bool ready_ = false;             // a factor (or the iterative solver's matrix) stands
  bool cholesky_current_ = false;  // CHOLMOD's factor is of the present matrix
  std::vector<int> unknown_of_node_;  // −1: held or mesh-free
  // A's entries between an unknown (row) and a held node (its node index),
  // which move to the right-hand side with the held value.
  std::vector<int> held_coupling_row_, held_coupling_node_;
  std::vector<double> held_coupling_value_;
  std::vector<int> unknown_node_;     // node of each unknown
  // Per tetrahedron, 16: where its (a, b) entry sits in the matrix (−1: none;
  // −2 − q: the held coupling q).
  std::vector<int> slots_;
  std::vector<int> diagonal_slot_;  // per unknown: where its diagonal entry sits in the matrix
  std::vector<int> pattern_outer_, pattern_inner_;  // of the factorised matrix
  // What the current factor was computed from.
  std::vector<Eigen::Vector3d> factorised_nodes_;
  std::vector<std::array<int, 4>> factorised_tetrahedra_;
  std::vector<char> factorised_held_;
  std::vector<double> factorised_weights_;
  double factorised_shift_ = 0;
  std::vector<double> factorised_diagonal_;
  std::vector<char> checked_anchored_;  // held or with a diagonal term, when factorised_tetrahedra_ passed the singularity check
  int analyses_ = 0, factorisations_ = 0, multigrid_builds_ = 0;
  int multigrid_baseline_ = 0;    // iterations of the first solve with the present hierarchy
  int direct_assemblies_left_ = 0;  // after a multigrid stall: assemblies still factorised by CHOLMOD
  bool multigrid_stale_ = false;  // a later solve took half as many more: rebuild
  Timings timings_;
};

}  // namespace millsim::pfem
