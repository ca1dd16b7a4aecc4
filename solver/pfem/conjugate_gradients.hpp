#pragma once
// Preconditioned conjugate gradients (Saad, Iterative Methods, Alg. 9.1)
// on every thread, with the sums of vector_kernels.hpp, so an iterate is
// the same at every thread count. The pressure's multigrid and the Jacobi
// solves of the viscous predictor both run it.

#include "vector_kernels.hpp"

#include <cmath>

namespace millsim::pfem {

// Σ a_i·b_i in the chunks' order.
inline double inner(const Eigen::VectorXd& a, const Eigen::VectorXd& b)
{
  return sum_over_chunks(a.size(), [&](Eigen::Index first, Eigen::Index last) {
    double sum = 0;
    for (Eigen::Index i = first; i < last; ++i) sum += a[i] * b[i];
    return sum;
  });
}

// From x to |b − a·x| ≤ tolerance·|b| (b = 0: x = 0), a symmetric positive
// definite, compressed and row by row; precondition(r, z) sets z ≈ a⁻¹·r
// (symmetric positive definite too). Returns the iterations; converged
// tells whether the tolerance was met within max_iterations.
template <class Matrix, class Precondition>
int preconditioned_conjugate_gradients(const Matrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance,
                                       int max_iterations, bool& converged, Precondition&& precondition)
{
  converged = true;
  const double threshold = tolerance * std::sqrt(inner(b, b));
  if (threshold == 0) {
    x.setZero();
    return 0;
  }
  const Eigen::Index n = b.size();
  Eigen::VectorXd r(n), z(n), q(n);
  for_each_row_product(a, x, [&](Eigen::Index i, double ax) { r[i] = b[i] - ax; });
  if (std::sqrt(inner(r, r)) <= threshold) return 0;
  precondition(r, z);
  Eigen::VectorXd p = z;
  double rz = inner(r, z);
  for (int iteration = 1; iteration <= max_iterations; ++iteration) {
    const double pq = sum_of_row_products(a, p, [&](Eigen::Index i, double ap) {
      q[i] = ap;
      return p[i] * ap;
    });
    const double alpha = rz / pq;
    const double rr = sum_over_chunks(n, [&](Eigen::Index first, Eigen::Index last) {
      double sum = 0;
      for (Eigen::Index i = first; i < last; ++i) {
        x[i] += alpha * p[i];
        r[i] -= alpha * q[i];
        sum += r[i] * r[i];
      }
      return sum;
    });
    if (std::sqrt(rr) <= threshold) return iteration;
    precondition(r, z);
    const double rz_next = inner(r, z);
    const double beta = rz_next / rz;
    for_each_chunk(n, [&](Eigen::Index first, Eigen::Index last) {
      for (Eigen::Index i = first; i < last; ++i) p[i] = z[i] + beta * p[i];
    });
    rz = rz_next;
  }
  converged = false;
  return max_iterations;
}

}  // namespace millsim::pfem
