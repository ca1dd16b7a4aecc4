#include "algebraic_multigrid.hpp"
#include "thread_blocks.hpp"
#include "conjugate_gradients.hpp"
#include "vector_kernels.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace millsim::pfem {

namespace {

using Matrix = AlgebraicMultigrid::Matrix;

// Couplings weaker than θ·√(a_ii·a_jj) do not join aggregates, θ = 0.08
// on the finest level and halved on each coarser one (Vaněk et al.): the
// Galerkin operators spread a row over more and weaker couplings, and with
// one θ for all the second level of the 7-point Laplacian barely coarsened
// (3651 to 3479 unknowns).
constexpr double strength_threshold = 0.08;

// ρ(D⁻¹A), A symmetric positive definite: the largest eigenvalue of the
// similar D^-½·A·D^-½, estimated by 20 Lanczos steps (the largest Ritz value
// of the tridiagonal they build, within about 1% from below on the meshes
// here; plain power iteration was still 16% low after 15 steps on the
// 7-point Laplacian, and a Chebyshev smoother amplifies every mode above
// its interval). The smoother's upper end, 1.1·ρ, allows for the shortfall.
double spectral_radius(const Matrix& a, const Eigen::VectorXd& diagonal)
{
  const Eigen::Index n = a.rows();
  const Eigen::VectorXd scale = diagonal.cwiseSqrt().cwiseInverse();
  Eigen::VectorXd q(n), previous = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) q[i] = 1.0 + 0.5 * std::sin(12.9898 * static_cast<double>(i));  // a fixed, rough start
  q /= std::sqrt(inner(q, q));
  std::vector<double> alpha, beta;
  const int steps = static_cast<int>(std::min<Eigen::Index>(20, n));
  for (int k = 0; k < steps; ++k) {
    Eigen::VectorXd w = scale.cwiseProduct(a * scale.cwiseProduct(q));
    if (k > 0) w -= beta.back() * previous;
    alpha.push_back(inner(q, w));
    w -= alpha.back() * q;
    const double norm = std::sqrt(inner(w, w));
    if (k + 1 == steps || norm <= 1e-12 * std::abs(alpha.back())) break;  // an invariant subspace: the Ritz values are exact
    beta.push_back(norm);
    previous = q;
    q = w / norm;
  }
  const auto m = static_cast<Eigen::Index>(alpha.size());
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index k = 0; k < m; ++k) {
    t(k, k) = alpha[static_cast<std::size_t>(k)];
    if (k + 1 < m) t(k, k + 1) = t(k + 1, k) = beta[static_cast<std::size_t>(k)];
  }
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(t, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}

// Aggregate of every unknown (Vaněk et al. Sec. 4.1): (1) a node whose
// strong neighbours are all free roots an aggregate of itself and them;
// (2) each node left joins the aggregate of (1) it couples to most strongly;
// (3) what is still left forms aggregates with its free strong neighbours.
std::vector<int> aggregate(const Matrix& a, const Eigen::VectorXd& diagonal, double threshold, int& count)
{
  const auto n = static_cast<std::size_t>(a.rows());
  std::vector<int> offset(n + 1, 0), neighbour;
  std::vector<double> coupling;
  neighbour.reserve(static_cast<std::size_t>(a.nonZeros()));
  coupling.reserve(static_cast<std::size_t>(a.nonZeros()));
  for (std::size_t i = 0; i < n; ++i) {
    for (Matrix::InnerIterator entry(a, static_cast<Eigen::Index>(i)); entry; ++entry) {
      const auto j = static_cast<std::size_t>(entry.col());
      const double strength = std::abs(entry.value());
      if (j != i &&
          strength >= threshold * std::sqrt(diagonal[static_cast<Eigen::Index>(i)] * diagonal[static_cast<Eigen::Index>(j)])) {
        neighbour.push_back(static_cast<int>(j));
        coupling.push_back(strength);
      }
    }
    offset[i + 1] = static_cast<int>(neighbour.size());
  }
  std::vector<int> of(n, -1);
  count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (of[i] >= 0) continue;
    bool free = true;
    for (int s = offset[i]; s < offset[i + 1] && free; ++s)
      free = of[static_cast<std::size_t>(neighbour[static_cast<std::size_t>(s)])] < 0;
    if (!free) continue;
    of[i] = count;
    for (int s = offset[i]; s < offset[i + 1]; ++s) of[static_cast<std::size_t>(neighbour[static_cast<std::size_t>(s)])] = count;
    ++count;
  }
  const std::vector<int> rooted = of;  // join only the aggregates of the first pass
  for (std::size_t i = 0; i < n; ++i) {
    if (of[i] >= 0) continue;
    double strongest = 0;
    for (int s = offset[i]; s < offset[i + 1]; ++s) {
      const int g = rooted[static_cast<std::size_t>(neighbour[static_cast<std::size_t>(s)])];
      if (g >= 0 && coupling[static_cast<std::size_t>(s)] > strongest) {
        strongest = coupling[static_cast<std::size_t>(s)];
        of[i] = g;
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (of[i] >= 0) continue;
    of[i] = count;
    for (int s = offset[i]; s < offset[i + 1]; ++s) {
      const auto j = static_cast<std::size_t>(neighbour[static_cast<std::size_t>(s)]);
      if (of[j] < 0) of[j] = count;
    }
    ++count;
  }
  return of;
}

// P = (I − ω·D⁻¹A)·P₀, P₀(i, g) = 1 where node i is in aggregate g: row i
// of A·P₀ sums a_ij over the j of each aggregate.
Matrix smoothed_prolongation(const Matrix& a, const Eigen::VectorXd& diagonal, const std::vector<int>& of, int aggregates,
                             double omega)
{
  const Eigen::Index n = a.rows();
  std::vector<std::pair<int, double>> row;
  Eigen::VectorXi sizes(n);
  std::vector<std::vector<std::pair<int, double>>> rows(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    row.clear();
    row.emplace_back(of[static_cast<std::size_t>(i)], 1.0);
    const double scale = omega / diagonal[i];
    for (Matrix::InnerIterator entry(a, i); entry; ++entry) {
      const int g = of[static_cast<std::size_t>(entry.col())];
      auto at = std::find_if(row.begin(), row.end(), [g](const auto& e) { return e.first == g; });
      if (at == row.end())
        row.emplace_back(g, -scale * entry.value());
      else
        at->second -= scale * entry.value();
    }
    std::sort(row.begin(), row.end());
    rows[static_cast<std::size_t>(i)] = row;
    sizes[i] = static_cast<int>(row.size());
  }
  Matrix p(n, aggregates);
  p.reserve(sizes);
  for (Eigen::Index i = 0; i < n; ++i)
    for (const auto& [g, value] : rows[static_cast<std::size_t>(i)]) p.insert(i, g) = value;
  p.makeCompressed();
  return p;
}

// left·right, both row by row (Gustavson's row-wise product: each row of the
// result summed in a dense accumulator over the right's columns). Each
// OpenMP thread takes a contiguous block of rows into buffers of its own,
// joined at the end; Eigen's sparse product runs on one thread.
Matrix multiply(const Matrix& left, const Matrix& right)
{
  const auto rows = static_cast<int>(left.rows());
  const auto columns = static_cast<std::size_t>(right.cols());
  const int *l_outer = left.outerIndexPtr(), *l_inner = left.innerIndexPtr(), *r_outer = right.outerIndexPtr(),
            *r_inner = right.innerIndexPtr();
  const double *l_value = left.valuePtr(), *r_value = right.valuePtr();
  Matrix product(rows, static_cast<Eigen::Index>(columns));
  int* outer = product.outerIndexPtr();  // per row its count first, then the offsets
  std::vector<std::vector<int>> inner_of(static_cast<std::size_t>(host_threads()));
  std::vector<std::vector<double>> values_of(inner_of.size());
  for_each_thread_block(static_cast<std::size_t>(rows), [&](const ThreadBlock& block) {
    std::vector<double> sum(columns, 0.0);
    std::vector<int> seen(columns, -1);
    std::vector<int>& inner = inner_of[static_cast<std::size_t>(block.thread)];
    std::vector<double>& values = values_of[static_cast<std::size_t>(block.thread)];
    for (int i = block.first; i < block.last; ++i) {
      const std::size_t row_start = inner.size();
      for (int a = l_outer[i]; a < l_outer[i + 1]; ++a) {
        const double l = l_value[a];
        const int k = l_inner[a];
        for (int b = r_outer[k]; b < r_outer[k + 1]; ++b) {
          const auto c = static_cast<std::size_t>(r_inner[b]);
          if (seen[c] != i) {
            seen[c] = i;
            sum[c] = 0;
            inner.push_back(static_cast<int>(c));
          }
          sum[c] += l * r_value[b];
        }
      }
      std::sort(inner.begin() + static_cast<std::ptrdiff_t>(row_start), inner.end());
      for (std::size_t at = row_start; at < inner.size(); ++at) values.push_back(sum[static_cast<std::size_t>(inner[at])]);
      outer[i + 1] = static_cast<int>(inner.size() - row_start);
    }
  });
  outer[0] = 0;
  for (int i = 0; i < rows; ++i) outer[i + 1] += outer[i];
  product.resizeNonZeros(outer[rows]);
  std::size_t at = 0;
  for (std::size_t t = 0; t < inner_of.size(); ++t) {
    std::copy(inner_of[t].begin(), inner_of[t].end(), product.innerIndexPtr() + at);
    std::copy(values_of[t].begin(), values_of[t].end(), product.valuePtr() + at);
    at += inner_of[t].size();
  }
  return product;
}

}  // namespace

void AlgebraicMultigrid::build(const Matrix& a)
{
  try {
    build_levels(a);
  } catch (...) {
    levels_.clear();  // no half-built hierarchy: built() is false
    throw;
  }
}

void AlgebraicMultigrid::build_levels(const Matrix& a)
{
  if (a.rows() != a.cols() || a.rows() == 0)
    throw std::invalid_argument("AlgebraicMultigrid: a square, non-empty matrix expected, got " + std::to_string(a.rows()) +
                                " × " + std::to_string(a.cols()));
  levels_.clear();
  levels_.emplace_back();
  levels_.back().a = a;
  levels_.back().a.makeCompressed();
  while (true) {
    Level& fine = levels_.back();
    const Eigen::VectorXd diagonal = fine.a.diagonal();
    if ((diagonal.array() <= 0).any()) throw std::invalid_argument("AlgebraicMultigrid: a diagonal entry is not positive");
    const double rho = spectral_radius(fine.a, diagonal);
    const double omega = 4.0 / (3.0 * rho);
    fine.inverse_diagonal = diagonal.cwiseInverse();
    fine.largest = rho;
    if (fine.a.rows() <= coarsest_size_) break;
    int count = 0;
    const double threshold = strength_threshold * std::pow(0.5, static_cast<double>(levels_.size() - 1));
    const std::vector<int> of = aggregate(fine.a, diagonal, threshold, count);
    if (5 * count > 4 * fine.a.rows()) break;  // it hardly coarsens (few strong couplings): solve this level directly
    fine.prolongation = smoothed_prolongation(fine.a, diagonal, of, count, omega);
    fine.restriction = fine.prolongation.transpose();
    fine.restriction.makeCompressed();  // the row products read the compressed arrays
    Matrix coarse = multiply(fine.restriction, multiply(fine.a, fine.prolongation));
    levels_.emplace_back();
    levels_.back().a = std::move(coarse);
  }
  const Eigen::SparseMatrix<double> coarsest = levels_.back().a;
  coarsest_.compute(coarsest);
  if (coarsest_.info() != Eigen::Success)
    throw std::runtime_error("AlgebraicMultigrid: the coarsest operator (" + std::to_string(coarsest.rows()) +
                             " unknowns) is not positive definite");
  for (Level& level : levels_) {
    const Eigen::Index n = level.a.rows();
    if (&level != &levels_.front()) {  // the finest level cycles on the caller's vectors
      level.b.resize(n);
      level.x.resize(n);
    }
    level.r.resize(n);
    level.d.resize(n);
    level.next.resize(n);
  }
}

double AlgebraicMultigrid::operator_complexity() const
{
  double nonzeros = 0;
  for (const Level& level : levels_) nonzeros += static_cast<double>(level.a.nonZeros());
  return levels_.empty() ? 0 : nonzeros / static_cast<double>(levels_.front().a.nonZeros());
}

void AlgebraicMultigrid::cycle(std::size_t level, const Eigen::VectorXd& b, Eigen::VectorXd& x) const
{
  const Level& l = levels_[level];
  if (level + 1 == levels_.size()) {
    x = coarsest_.solve(b);
    return;
  }
  smooth(l, b, x, true);
  const Level& coarse = levels_[level + 1];
  for_each_row_product(l.restriction, l.r, [&](Eigen::Index i, double restricted) { coarse.b[i] = restricted; });
  cycle(level + 1, coarse.b, coarse.x);
  for_each_row_product(l.prolongation, coarse.x, [&](Eigen::Index i, double correction) { x[i] += correction; });
  smooth(l, b, x, false);
}

void AlgebraicMultigrid::smooth(const Level& l, const Eigen::VectorXd& b, Eigen::VectorXd& x, bool pre) const
{
  // The Chebyshev iteration for A·x = b preconditioned by D⁻¹ on the
  // interval [upper/30, upper] (Saad, Iterative Methods, Alg. 12.1): 1.1·ρ
  // above the Lanczos estimate, which is from below, and a lower
  // end that leaves the smooth modes to the coarse levels. Each pass over
  // the rows takes one product with A and the updates that follow it in
  // the same row (vector_kernels.hpp): the product reads d (or x) of the
  // other rows, so the new step goes to `next` and x takes a row's steps
  // only in that row.
  const double upper = 1.1 * l.largest, lower = upper / 30;
  const double centre = (upper + lower) / 2, half_width = (upper - lower) / 2, sigma = centre / half_width;
  const Eigen::VectorXd& inverse_diagonal = l.inverse_diagonal;
  Eigen::VectorXd &r = l.r, &d = l.d, &next = l.next;
  if (pre) {  // from x = 0: r = b, x = d
    for_each_chunk(b.size(), [&](Eigen::Index first, Eigen::Index last) {
      for (Eigen::Index i = first; i < last; ++i) x[i] = d[i] = inverse_diagonal[i] * b[i] / centre;
    });
  } else {  // x not yet advanced by d: the first update below adds both (x + d) + next
    for_each_row_product(l.a, x, [&](Eigen::Index i, double ax) {
      r[i] = b[i] - ax;
      d[i] = inverse_diagonal[i] * r[i] / centre;
    });
  }
  double rho = 1 / sigma;
  for (int k = 1; k < degree_; ++k) {
    const double rho_next = 1 / (2 * sigma - rho);
    const double keep = rho_next * rho, gain = 2 * rho_next / half_width;
    const Eigen::VectorXd& residual_before = pre && k == 1 ? b : r;  // from x = 0 the residual is b
    const bool add_first_step = !pre && k == 1;
    for_each_row_product(l.a, d, [&](Eigen::Index i, double ad) {
      r[i] = residual_before[i] - ad;
      next[i] = keep * d[i] + gain * (inverse_diagonal[i] * r[i]);
      x[i] = (add_first_step ? x[i] + d[i] : x[i]) + next[i];
    });
    d.swap(next);
    rho = rho_next;
  }
  if (degree_ == 1 && !pre) {
    for_each_chunk(x.size(), [&](Eigen::Index first, Eigen::Index last) {
      for (Eigen::Index i = first; i < last; ++i) x[i] += d[i];
    });
  }
  if (pre) {  // the last residual only feeds the restriction
    const Eigen::VectorXd& residual_before = degree_ == 1 ? b : r;
    for_each_row_product(l.a, d, [&](Eigen::Index i, double ad) { r[i] = residual_before[i] - ad; });
  }
}

void AlgebraicMultigrid::apply(const Eigen::VectorXd& r, Eigen::VectorXd& z) const
{
  z.resize(r.size());
  cycle(0, r, z);
}

int AlgebraicMultigrid::solve(const Matrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance, int max_iterations,
                              bool& converged) const
{
  Matrix compressed;
  if (!a.isCompressed()) (compressed = a).makeCompressed();
  return preconditioned_conjugate_gradients(a.isCompressed() ? a : compressed, b, x, tolerance, max_iterations, converged,
                                            [this](const Eigen::VectorXd& r, Eigen::VectorXd& z) { apply(r, z); });
}

}  // namespace millsim::pfem
