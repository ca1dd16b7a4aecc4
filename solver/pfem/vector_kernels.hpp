#pragma once
// Passes over the rows of the iterative solvers' vectors on every OpenMP
// thread (one thread in a build without OpenMP), in fixed chunks of rows:
// a sum is summed within each chunk in row order and then over the chunks
// in order, so it is the same at every thread count (runs stay
// reproducible, and the Serial and OpenMP builds agree).
//
// The row products fuse a sparse matrix–vector product with what is done
// to that row after it (a residual, the next step of a smoother), so a
// vector is read and written once per product, not once per operation.
// Eigen's own vector operations run on one thread.

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <algorithm>
#include <vector>

namespace millsim::pfem {

constexpr Eigen::Index vector_chunk_rows = 1024;

// body(first, last) over the chunks of `chunk` rows that cover [0, n), on
// every thread if `parallel`.
template <class Body>
void over_chunks(Eigen::Index n, Eigen::Index chunk, bool parallel, Body&& body)
{
  const Eigen::Index chunks = (n + chunk - 1) / chunk;
  (void)parallel;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) if (parallel && chunks >= 2)
#endif
  for (Eigen::Index c = 0; c < chunks; ++c) body(c * chunk, std::min(n, (c + 1) * chunk));
}

// Σ over those chunks of body(first, last), each chunk's term summed in
// order, then the chunks in order.
template <class Body>
double sum_over_chunks(Eigen::Index n, Eigen::Index chunk, bool parallel, Body&& body)
{
  std::vector<double> partial(static_cast<std::size_t>((n + chunk - 1) / chunk));
  over_chunks(n, chunk, parallel,
              [&](Eigen::Index first, Eigen::Index last) { partial[static_cast<std::size_t>(first / chunk)] = body(first, last); });
  double sum = 0;
  for (const double p : partial) sum += p;
  return sum;
}

// A vector's passes: chunks of 1024 rows, on every thread from 4096 rows
// (a parallel region costs more than a shorter pass).
template <class Body>
void for_each_chunk(Eigen::Index n, Body&& body)
{
  over_chunks(n, vector_chunk_rows, n >= 4096, body);
}
template <class Body>
double sum_over_chunks(Eigen::Index n, Body&& body)
{
  return sum_over_chunks(n, vector_chunk_rows, n >= 4096, body);
}

// A row product's chunks: about 16 384 nonzeros each (1024 rows of the
// finest pressure matrix, fewer of the coarse levels' denser rows), fixed
// by the matrix alone, so the sums do not depend on the threads; on every
// thread from 20 000 nonzeros, as Eigen's product.
template <class Matrix>
Eigen::Index row_chunk(const Matrix& a)
{
  const Eigen::Index per_row = std::max<Eigen::Index>(1, a.nonZeros() / std::max<Eigen::Index>(1, a.rows()));
  return std::clamp<Eigen::Index>(16384 / per_row, 16, vector_chunk_rows);
}

// (A·v)_i: the row's terms summed in the order stored, as Eigen's product
// does. A compressed, row by row.
template <class Matrix>
inline double row_product(const Matrix& a, const Eigen::VectorXd& v, Eigen::Index i)
{
  const int* column = a.innerIndexPtr();
  const double* value = a.valuePtr();
  double sum = 0;
  for (int k = a.outerIndexPtr()[i], end = a.outerIndexPtr()[i + 1]; k < end; ++k) sum += value[k] * v[column[k]];
  return sum;
}

// use(i, (A·v)_i) for every row i; use may write row i of any vector but v.
template <class Matrix, class Use>
void for_each_row_product(const Matrix& a, const Eigen::VectorXd& v, Use&& use)
{
  over_chunks(a.rows(), row_chunk(a), a.nonZeros() >= 20000, [&](Eigen::Index first, Eigen::Index last) {
    for (Eigen::Index i = first; i < last; ++i) use(i, row_product(a, v, i));
  });
}

// Σ_i use(i, (A·v)_i), summed as sum_over_chunks sums.
template <class Matrix, class Use>
double sum_of_row_products(const Matrix& a, const Eigen::VectorXd& v, Use&& use)
{
  return sum_over_chunks(a.rows(), row_chunk(a), a.nonZeros() >= 20000, [&](Eigen::Index first, Eigen::Index last) {
    double sum = 0;
    for (Eigen::Index i = first; i < last; ++i) sum += use(i, row_product(a, v, i));
    return sum;
  });
}

}  // namespace millsim::pfem
