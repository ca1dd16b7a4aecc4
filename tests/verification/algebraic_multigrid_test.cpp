// Smoothed-aggregation multigrid as the pressure solve's preconditioner
// (solver/pfem/algebraic_multigrid): on the 7-point Laplacian of the unit
// cube (Dirichlet), whose eigenvectors are known in closed form, against
// that closed form, and the properties conjugate gradients rely on: a
// symmetric cycle, and iterations that do not grow with the grid as
// Jacobi-preconditioned ones do.

#include "solver/pfem/algebraic_multigrid.hpp"

#include <gtest/gtest.h>
#include <Eigen/IterativeLinearSolvers>

#include <array>
#include <cmath>
#include <vector>

namespace millsim::pfem {
namespace {

using Matrix = AlgebraicMultigrid::Matrix;
const double pi = std::acos(-1.0);

// The 7-point Laplacian of the n³ interior nodes of the unit cube, h = 1/(n+1).
Matrix lattice_laplacian(int n)
{
  const double h = 1.0 / (n + 1);
  auto index = [n](int i, int j, int k) { return (k * n + j) * n + i; };
  std::vector<Eigen::Triplet<double>> entries;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int row = index(i, j, k);
        entries.emplace_back(row, row, 6 / (h * h));
        const int step[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        for (const auto& s : step)
          for (int sign : {-1, 1}) {
            const int a = i + sign * s[0], b = j + sign * s[1], c = k + sign * s[2];
            if (a >= 0 && a < n && b >= 0 && b < n && c >= 0 && c < n) entries.emplace_back(row, index(a, b, c), -1 / (h * h));
          }
      }
  Matrix m(n * n * n, n * n * n);
  m.setFromTriplets(entries.begin(), entries.end());
  return m;
}

// sin(pπx)·sin(qπy)·sin(rπz) at the nodes: an eigenvector of the lattice
// Laplacian with λ = (4/h²)·(sin²(pπh/2) + sin²(qπh/2) + sin²(rπh/2)).
Eigen::VectorXd mode(int n, int p, int q, int r, double& eigenvalue)
{
  const double h = 1.0 / (n + 1);
  auto s2 = [h](int m) { return std::pow(std::sin(m * pi * h / 2), 2); };
  eigenvalue = 4 / (h * h) * (s2(p) + s2(q) + s2(r));
  Eigen::VectorXd v(n * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        v[(k * n + j) * n + i] = std::sin(p * pi * (i + 1) * h) * std::sin(q * pi * (j + 1) * h) * std::sin(r * pi * (k + 1) * h);
  return v;
}

int iterations_to(const Matrix& a, Eigen::Index coarsest, double tolerance, Eigen::VectorXd& x, const Eigen::VectorXd& b,
                  int& levels)
{
  AlgebraicMultigrid multigrid;
  multigrid.set_coarsest_size(coarsest);
  multigrid.build(a);
  levels = multigrid.levels();
  x = Eigen::VectorXd::Zero(b.size());
  bool converged = false;
  const int iterations = multigrid.solve(a, b, x, tolerance, 500, converged);
  EXPECT_TRUE(converged);
  return iterations;
}

TEST(AlgebraicMultigrid, SolvesTheLatticeLaplacianToItsClosedForm)
{
  // A·x = v for an eigenvector v: x = v/λ. Relative residual 1e-12 bounds
  // the relative error by κ·1e-12, κ = λ_max/λ_min ≈ 4·(n+1)²/π² ≈ 420 at
  // n = 31: 1e-9 leaves a factor 2.
  const int n = 31;
  const Matrix a = lattice_laplacian(n);
  for (const auto& [p, q, r] : {std::array<int, 3>{1, 1, 1}, {1, 2, 3}, {7, 5, 11}}) {
    double eigenvalue = 0;
    const Eigen::VectorXd v = mode(n, p, q, r, eigenvalue);
    Eigen::VectorXd x;
    int levels = 0;
    iterations_to(a, 50, 1e-12, x, v, levels);
    EXPECT_GE(levels, 3);  // the cycle really runs through coarse levels
    EXPECT_LT((x - v / eigenvalue).norm(), 1e-9 * (v / eigenvalue).norm()) << p << q << r;
  }
}

TEST(AlgebraicMultigrid, TheCycleIsSymmetric)
{
  // Conjugate gradients need a symmetric preconditioner M: u·(M·w) =
  // w·(M·u) to round-off (1e-12 of |u|·|M·w|, the sums' length times ε).
  const Matrix a = lattice_laplacian(15);
  AlgebraicMultigrid multigrid;
  multigrid.set_coarsest_size(50);
  multigrid.build(a);
  ASSERT_GE(multigrid.levels(), 3);
  Eigen::VectorXd u(a.rows()), w(a.rows()), mu, mw;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    u[i] = std::sin(0.37 * static_cast<double>(i)) + 0.1;
    w[i] = std::cos(1.13 * static_cast<double>(i) * static_cast<double>(i));
  }
  multigrid.apply(u, mu);
  multigrid.apply(w, mw);
  EXPECT_NEAR(u.dot(mw), w.dot(mu), 1e-12 * u.norm() * mw.norm());
  EXPECT_GT(u.dot(mu), 0);  // and positive definite along u
}

TEST(AlgebraicMultigrid, IterationsBarelyGrowWithTheGridUnlikeJacobis)
{
  // Halving h doubles √κ, and with it Jacobi-preconditioned conjugate
  // gradients' iterations; a multigrid cycle's contraction does not depend
  // on h, so its iterations stay nearly the same (bound: +30%, and in any
  // case a fifth of Jacobi's at the finer grid).
  int multigrid[2], jacobi[2];
  const int sizes[2] = {15, 31};
  for (int g = 0; g < 2; ++g) {
    const Matrix a = lattice_laplacian(sizes[g]);
    Eigen::VectorXd b(a.rows());  // every mode present: rough values
    for (Eigen::Index i = 0; i < b.size(); ++i) b[i] = std::sin(12.9898 * static_cast<double>(i) * static_cast<double>(i));
    Eigen::VectorXd x;
    int levels = 0;
    multigrid[g] = iterations_to(a, 50, 1e-10, x, b, levels);
    Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper> cg;
    cg.setTolerance(1e-10);
    cg.compute(a);
    x = cg.solve(b);
    jacobi[g] = static_cast<int>(cg.iterations());
  }
  // The premise: Jacobi's iterations grow as √κ ∝ 1/h, so they double when
  // h halves (1.8: the count's few iterations of rounding either way).
  EXPECT_GT(jacobi[1], 1.8 * jacobi[0]);
  EXPECT_LE(multigrid[1], 1.3 * multigrid[0])
      << multigrid[0] << " then " << multigrid[1] << "; Jacobi " << jacobi[0] << " then " << jacobi[1];
  EXPECT_LT(5 * multigrid[1], jacobi[1]) << multigrid[1] << " against " << jacobi[1];
}

TEST(AlgebraicMultigrid, AMatrixItCannotTakeLeavesNothingBuilt)
{
  // A zero on the diagonal (no positive definite matrix has one): refused,
  // and no half-built hierarchy is left to precondition with
  // (LaplaceSystem then solves the matrix by CHOLMOD).
  AlgebraicMultigrid multigrid;
  multigrid.build(lattice_laplacian(7));
  ASSERT_TRUE(multigrid.built());
  Matrix broken = lattice_laplacian(7);
  broken.coeffRef(100, 100) = 0;
  EXPECT_THROW(multigrid.build(broken), std::invalid_argument);
  EXPECT_FALSE(multigrid.built());
}

}  // namespace
}  // namespace millsim::pfem
