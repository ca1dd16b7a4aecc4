#pragma once
// The pressure Poisson system of the fractional step (paper Eq. 9) on the
// P1 fluid mesh: the Laplacian K_ab = Σ_e w_e·V_e·∇N_a·∇N_b over the fluid
// tetrahedra, with p = 0 held at the given nodes (free surface, outflow; the
// walls are the natural Neumann boundary), factorised by CHOLMOD.
//
// The symbolic analysis (fill-reducing ordering, elimination tree) depends
// only on the matrix pattern, so it is kept while the mesh connectivity and
// the held nodes stay the same (between remeshes) and redone after a change;
// each assembly refactorises numerically (the node positions move), unless
// the nodes, tetrahedra and held nodes are all unchanged since the last
// factorisation (a fixed, Eulerian mesh), when the factor is reused as is.

#include <Eigen/Core>

#include <array>
#include <memory>
#include <vector>

namespace millsim::pfem {

class PressurePoisson {
public:
  PressurePoisson();
  ~PressurePoisson();
  PressurePoisson(const PressurePoisson&) = delete;
  PressurePoisson& operator=(const PressurePoisson&) = delete;

  // Assembles and factorises K. held_at_zero: per node. Nodes in no
  // tetrahedron carry no unknown. Throws std::runtime_error when K is
  // singular: a fluid region with no held node (a closed box full of fluid
  // with no free surface and no outflow fixes p only up to a constant).
  // weights: per tetrahedron, a factor w_e on its V_e·∇N_a·∇N_b (all > 0;
  // empty: 1), as the pressure stabilisation of the fractional step needs.
  void assemble(const std::vector<Eigen::Vector3d>& nodes, const std::vector<std::array<int, 4>>& tetrahedra,
                const std::vector<char>& held_at_zero, const std::vector<double>& weights = {});

  // p with K·p = rhs at the free nodes (rhs per node, in the units of K·p:
  // m·Pa here; entries of held and mesh-free nodes are ignored); p = 0 at the
  // others.
  std::vector<double> solve(const std::vector<double>& rhs) const;

  int unknowns() const { return static_cast<int>(unknown_node_.size()); }
  int analyses() const { return analyses_; }            // symbolic analyses so far
  int factorisations() const { return factorisations_; }  // numerical factorisations so far

  struct Timings {
    double assemble_s = 0, analyse_s = 0, factorise_s = 0;
    mutable double solve_s = 0;
  };
  const Timings& last_timings() const { return timings_; }

private:
  struct Cholmod;
  std::unique_ptr<Cholmod> cholmod_;
  std::vector<int> unknown_of_node_;  // −1: held or mesh-free
  std::vector<int> unknown_node_;     // node of each unknown
  std::vector<int> pattern_outer_, pattern_inner_;  // of the factorised matrix
  // What the current factor was computed from.
  std::vector<Eigen::Vector3d> factorised_nodes_;
  std::vector<std::array<int, 4>> factorised_tetrahedra_;
  std::vector<char> factorised_held_;
  std::vector<double> factorised_weights_;
  int analyses_ = 0, factorisations_ = 0;
  Timings timings_;
};

}  // namespace millsim::pfem
