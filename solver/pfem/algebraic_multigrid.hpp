#pragma once
// Smoothed-aggregation algebraic multigrid (Vaněk, Mandel & Brezina,
// Computing 56:179, 1996) as the preconditioner of conjugate gradients for
// the pressure Poisson equation, whose Jacobi-preconditioned iterations grow
// as N^1.3 (docs/performance.md: 729 at 1e5 nodes, 1739 at 1e6).
//
// Set-up, level by level until at most `coarsest_size` unknowns remain:
//   strong couplings  |a_ij| ≥ θ·√(a_ii·a_jj), θ = 0.08;
//   aggregates        a node and its strong neighbours, then the rest joined
//                     to the aggregate they couple to most strongly;
//   prolongator       P = (I − ω·D⁻¹A)·P₀, P₀ the aggregates' indicator (the
//                     constant, the Laplacian's near null space),
//                     ω = 4/(3·ρ(D⁻¹A)), ρ by 20 Lanczos steps;
//   coarse operator   A_c = Pᵀ·A·P (Galerkin).
// One V-cycle is the preconditioner: a Chebyshev polynomial smoother in
// D⁻¹A (Adams, Brezina, Hu & Tuminaro, J. Comput. Phys. 188:593, 2003: it
// damps the eigenvalues in [ρ/30, 1.1·ρ], only matrix-vector products, so
// every thread runs it) before and after the coarse correction, the same
// polynomial both times, so that the cycle is symmetric, as conjugate
// gradients need; a Cholesky factor on the coarsest level.

#include <Eigen/Core>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <vector>

namespace millsim::pfem {

class AlgebraicMultigrid {
public:
  // Both halves of a symmetric matrix, row by row (each row's product is
  // one thread's: vector_kernels.hpp).
  using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

  // The hierarchy of a (symmetric positive definite). Throws
  // std::invalid_argument for a matrix that is not square or has a diagonal
  // entry that is not positive, std::runtime_error when the coarsest level
  // is not positive definite; then nothing is built.
  void build(const Matrix& a);
  bool built() const { return !levels_.empty(); }

  // z ≈ A⁻¹·r by one V-cycle from z = 0.
  void apply(const Eigen::VectorXd& r, Eigen::VectorXd& z) const;

  // Preconditioned conjugate gradients on a (the matrix the hierarchy was
  // built from, or one close to it: the hierarchy stays a symmetric
  // positive definite preconditioner) from x to |b − a·x| ≤ tolerance·|b|.
  // Returns the iterations; converged tells whether the tolerance was met
  // within max_iterations.
  int solve(const Matrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance, int max_iterations,
            bool& converged) const;

  int levels() const { return static_cast<int>(levels_.size()); }
  Eigen::Index unknowns(int level) const { return levels_[static_cast<std::size_t>(level)].a.rows(); }
  // Nonzeros of every level's operator over those of the finest.
  double operator_complexity() const;

  // Smaller hierarchies for tests: stop coarsening at this many unknowns.
  void set_coarsest_size(Eigen::Index size) { coarsest_size_ = size; }

private:
  struct Level {
    Matrix a;  // this level's operator
    Eigen::VectorXd inverse_diagonal;
    double largest = 0;                  // ρ(D⁻¹A), estimated
    Matrix prolongation, restriction;    // to this level from the next coarser one, and back (Pᵀ)
    mutable Eigen::VectorXd b, x;        // the cycle's right-hand side and iterate (coarse levels; the finest uses the caller's)
    mutable Eigen::VectorXd r, d, next;  // its residual, step and the step after
  };
  void build_levels(const Matrix& a);
  void cycle(std::size_t level, const Eigen::VectorXd& b, Eigen::VectorXd& x) const;  // x ≈ A⁻¹·b on that level
  // Chebyshev smoothing of x on that level. Before the coarse correction
  // (pre): from x = 0, leaving r = b − A·x for the restriction; after it:
  // from its x, r left stale (nothing reads it, so its product is saved).
  void smooth(const Level& level, const Eigen::VectorXd& b, Eigen::VectorXd& x, bool pre) const;

  std::vector<Level> levels_;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> coarsest_;
  Eigen::Index coarsest_size_ = 500;
  int degree_ = 2;  // of the Chebyshev polynomial: matrix-vector products per smoothing
};

}  // namespace millsim::pfem
