#include "laplace_system.hpp"

#include "algebraic_multigrid.hpp"
#include "blas_threads.hpp"
#include "cholmod_library.hpp"
#include "conjugate_gradients.hpp"
#include "p1_tetrahedron.hpp"
#include "thread_blocks.hpp"

#include <Eigen/Sparse>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>
#include <utility>

namespace millsim::pfem {

// Made at the first factorisation, which loads the library
// (cholmod_library.hpp): a system that the iterative solvers handle alone
// never maps it.
struct LaplaceSystem::Cholmod {
  const CholmodLibrary& lib = cholmod_library();
  cholmod_common common;
  cholmod_factor* factor = nullptr;
  Cholmod() { lib.start(&common); }
  ~Cholmod()
  {
    free_factor();
    lib.finish(&common);
  }
  void free_factor()
  {
    if (factor) lib.free_factor(&factor, &common);
  }
};

struct LaplaceSystem::Sparse {
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> matrix;  // upper triangle
  // Both halves, row by row, for the conjugate gradients: a row's product
  // is one thread's (vector_kernels.hpp), where one triangle's would scatter.
  Eigen::SparseMatrix<double, Eigen::RowMajor, int> symmetric;
  std::vector<int> mirror;  // per entry of `symmetric`, where it sits in `matrix`
  Eigen::VectorXd inverse_diagonal;  // the Jacobi preconditioner
  AlgebraicMultigrid multigrid;
  int iteration_limit = 0;  // 0: twice the unknowns
};

std::vector<int> pieces_without_held_node(std::size_t node_count, const std::vector<std::array<int, 4>>& tetrahedra, const std::vector<char>& held)
{
  std::vector<int> parent(node_count);
  for (std::size_t i = 0; i < node_count; ++i) parent[i] = static_cast<int>(i);
  auto root = [&](int i) {
    while (parent[static_cast<std::size_t>(i)] != i) i = parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    return i;
  };
  for (const auto& t : tetrahedra)
    for (int a = 1; a < 4; ++a) parent[static_cast<std::size_t>(root(t[a]))] = root(t[0]);
  std::vector<char> piece_held(node_count, 0);
  for (std::size_t i = 0; i < node_count; ++i)
    if (held[i]) piece_held[static_cast<std::size_t>(root(static_cast<int>(i)))] = 1;
  std::vector<int> unheld;
  for (const auto& t : tetrahedra) {
    const auto r = static_cast<std::size_t>(root(t[0]));
    if (piece_held[r]) continue;
    piece_held[r] = 1;  // report each piece once
    unheld.push_back(t[0]);
  }
  return unheld;
}

namespace {

// Where the iterative solves stop: |b − A·x| ≤ 1e-10·|b|.
constexpr double relative_tolerance = 1e-10;

// Up to this many unknowns CHOLMOD's factor fits comfortably and costs
// about what a few hundred multigrid iterations do (at 1e5 nodes: 2.0 s to
// factorise against 17 ms per iteration, docs/performance.md).
constexpr int direct_unknowns = 100000;
// There, a multigrid solve that has not converged after this many
// iterations (17–34 on good meshes of 4e3 to 1e5 nodes; 84 at 1e6) is
// handed to CHOLMOD. When the hierarchy was built for that very matrix, it
// is not working on it (the flat slivers of a remeshed lattice: 500–970
// iterations in the dam break at a/20), and the next direct_spell
// assemblies are factorised directly before the multigrid is tried again.
constexpr int stalled_iterations = 200;
constexpr int direct_spell = 50;

double seconds_since(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

LaplaceSystem::LaplaceSystem(LinearSolver solver)
  : solver_(solver), sparse_(std::make_unique<Sparse>())
{
}
LaplaceSystem::~LaplaceSystem() = default;

void LaplaceSystem::set_iteration_limit(int iterations)
{
  sparse_->iteration_limit = iterations;
}

void LaplaceSystem::assemble(const std::vector<Eigen::Vector3d>& nodes, const std::vector<std::array<int, 4>>& tetrahedra,
                             const std::vector<char>& held, const std::vector<double>& weights, double mass_shift,
                             const std::vector<double>& diagonal, const std::vector<P1Tetrahedron>& elements)
{
  if (!diagonal.empty() && diagonal.size() != nodes.size())
    throw std::invalid_argument("LaplaceSystem: " + std::to_string(nodes.size()) + " nodes but " + std::to_string(diagonal.size()) +
                                " diagonal entries");
  if (!weights.empty() && weights.size() != tetrahedra.size())
    throw std::invalid_argument("LaplaceSystem: " + std::to_string(tetrahedra.size()) + " tetrahedra but " + std::to_string(weights.size()) +
                                " weights");
  if (held.size() != nodes.size())
    throw std::invalid_argument("LaplaceSystem: " + std::to_string(nodes.size()) + " nodes but " + std::to_string(held.size()) +
                                " held flags");
  if (!elements.empty() && elements.size() != tetrahedra.size())
    throw std::invalid_argument("LaplaceSystem: " + std::to_string(tetrahedra.size()) + " tetrahedra but " +
                                std::to_string(elements.size()) + " elements");
  std::vector<char> anchored = held;  // held, or with a diagonal term of its own
  for (std::size_t a = 0; a < diagonal.size(); ++a) anchored[a] = anchored[a] || diagonal[a] > 0;
  // (The connectivity walk is skipped for the mesh and anchors it last passed.)
  const bool same_tetrahedra = ready_ && tetrahedra == factorised_tetrahedra_;
  const bool checked = same_tetrahedra && anchored == checked_anchored_;
  if (mass_shift == 0 && !checked && !pieces_without_held_node(nodes.size(), tetrahedra, anchored).empty())
    throw std::runtime_error("LaplaceSystem: the Laplacian is singular: a fluid region has no node held at p = 0 "
                             "(no free surface, no outflow)");
  auto start = std::chrono::steady_clock::now();
  if (same_tetrahedra && nodes == factorised_nodes_ && held == factorised_held_ && weights == factorised_weights_ &&
      mass_shift == factorised_shift_ && diagonal == factorised_diagonal_ && !multigrid_stale_) {
    timings_ = Timings{};  // the same matrix: the factor stands
    return;
  }
  timings_ = Timings{};
  // The matrix's structure depends only on the tetrahedra and the held
  // nodes: when both are as at the last assembly (the nodes have only
  // moved), the values are summed straight into the stored pattern, with no
  // triplets to sort.
  const bool same_structure = same_tetrahedra && held == factorised_held_;
  ready_ = false;
  if (!same_structure) {
    unknown_of_node_.assign(nodes.size(), -1);
    unknown_node_.clear();
    for (const auto& t : tetrahedra)
      for (int a : t)
        if (!held[static_cast<std::size_t>(a)] && unknown_of_node_[static_cast<std::size_t>(a)] < 0) {
          unknown_of_node_[static_cast<std::size_t>(a)] = static_cast<int>(unknown_node_.size());
          unknown_node_.push_back(a);
        }
  }
  const int n = unknowns();
  if (n == 0) {  // every node held (or no mesh): p = 0, nothing to factorise
    if (cholmod_) cholmod_->free_factor();
    pattern_outer_.clear();
    pattern_inner_.clear();
    return;
  }

  // Every entry of tetrahedron `index`: (a, b, row, column, value), column
  // −1 for a held node; `wanted(row, column)` first, so that only the
  // entries wanted are computed.
  auto entries_of = [&](std::size_t index, auto&& wanted, auto&& use) {
    const auto& t = tetrahedra[index];
    const double weight = weights.empty() ? 1.0 : weights[index];
    P1Tetrahedron computed;
    const P1Tetrahedron* e = &computed;
    if (elements.empty())
      computed = p1_tetrahedron({nodes[static_cast<std::size_t>(t[0])], nodes[static_cast<std::size_t>(t[1])],
                                 nodes[static_cast<std::size_t>(t[2])], nodes[static_cast<std::size_t>(t[3])]});
    else
      e = &elements[index];
    std::array<int, 4> unknown{};
    for (int a = 0; a < 4; ++a)
      unknown[static_cast<std::size_t>(a)] = unknown_of_node_[static_cast<std::size_t>(t[static_cast<std::size_t>(a)])];
    for (int a = 0; a < 4; ++a) {
      const int row = unknown[static_cast<std::size_t>(a)];
      if (row < 0) continue;
      for (int b = 0; b < 4; ++b) {
        const int column = unknown[static_cast<std::size_t>(b)];
        if (wanted(row, column))
          use(a, b, row, column,
              weight * e->volume * e->gradient.row(a).dot(e->gradient.row(b)) + (a == b ? mass_shift * e->volume / 4 : 0.0));
      }
    }
  };
  auto for_each_entry = [&](auto&& use) {
    for (std::size_t index = 0; index < tetrahedra.size(); ++index)
      entries_of(
          index, [](int, int) { return true; },
          [&](int a, int b, int row, int column, double value) { use(index, a, b, row, column, value); });
  };
  // Upper triangle only (CHOLMOD reads a symmetric matrix from one half);
  // the entries between unknowns and held nodes kept aside.
  auto& k = sparse_->matrix;
  // Where entry (row, column), row ≤ column, sits in k's values: in column
  // `column`, at the position of `row` among its sorted rows.
  auto upper_index = [&k](int row, int column) {
    const int* first = k.innerIndexPtr() + k.outerIndexPtr()[column];
    const int* last = k.innerIndexPtr() + k.outerIndexPtr()[column + 1];
    return static_cast<int>(std::lower_bound(first, last, row) - k.innerIndexPtr());
  };
  if (same_structure) {
    // Each thread sums the columns of its block of unknowns (and writes the
    // held couplings of its rows), walking the tetrahedra in order: the sums
    // of one thread, to the bit (thread_blocks.hpp).
    double* values = k.valuePtr();
    const int* column_start = k.outerIndexPtr();
    for_each_thread_block(static_cast<std::size_t>(n), [&](const ThreadBlock& block) {
      std::fill(values + column_start[block.first], values + column_start[block.last], 0.0);
      for (std::size_t index = 0; index < tetrahedra.size(); ++index) {
        const auto& t = tetrahedra[index];
        bool mine = false;
        for (int a : t) mine = mine || block.owns(unknown_of_node_[static_cast<std::size_t>(a)]);
        if (!mine) continue;
        entries_of(
            index, [&](int row, int column) { return column < 0 ? block.owns(row) : column >= row && block.owns(column); },
            [&](int a, int b, int, int column, double value) {
              const int slot = slots_[16 * index + static_cast<std::size_t>(4 * a + b)];
              if (column < 0)
                held_coupling_value_[static_cast<std::size_t>(-2 - slot)] = value;
              else
                values[slot] += value;
            });
      }
    });
  } else {
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(tetrahedra.size() * 10);
    held_coupling_row_.clear();
    held_coupling_node_.clear();
    held_coupling_value_.clear();
    for_each_entry([&](std::size_t index, int, int b, int row, int column, double value) {
      if (column < 0) {
        held_coupling_row_.push_back(row);
        held_coupling_node_.push_back(tetrahedra[index][static_cast<std::size_t>(b)]);
        held_coupling_value_.push_back(value);
        return;
      }
      if (column >= row) entries.emplace_back(row, column, value);
    });
    k.resize(n, n);
    k.setFromTriplets(entries.begin(), entries.end());
    k.makeCompressed();
    // Where each (tetrahedron, a, b) entry of the upper triangle lives; for
    // an entry against a held node, −2 − its place among the couplings.
    slots_.assign(16 * tetrahedra.size(), -1);
    int coupling = 0;
    for_each_entry([&](std::size_t index, int a, int b, int row, int column, double) {
      if (column < 0) {
        slots_[16 * index + static_cast<std::size_t>(4 * a + b)] = -2 - coupling++;
        return;
      }
      if (column >= row) slots_[16 * index + static_cast<std::size_t>(4 * a + b)] = upper_index(row, column);
    });
    diagonal_slot_.resize(static_cast<std::size_t>(n));  // every unknown has its diagonal: it is in a tetrahedron
    for (int row = 0; row < n; ++row) diagonal_slot_[static_cast<std::size_t>(row)] = upper_index(row, row);
  }
  for (std::size_t a = 0; a < diagonal.size(); ++a) {
    const int row = unknown_of_node_[a];
    if (row >= 0 && diagonal[a] != 0) k.valuePtr()[diagonal_slot_[static_cast<std::size_t>(row)]] += diagonal[a];
  }
  timings_.assemble_s = seconds_since(start);
  auto remember = [&] {
    factorised_nodes_ = nodes;
    if (!same_structure) factorised_tetrahedra_ = tetrahedra;
    if (mass_shift == 0)
      checked_anchored_ = anchored;
    else
      checked_anchored_.clear();
    factorised_held_ = held;
    factorised_weights_ = weights;
    factorised_shift_ = mass_shift;
    factorised_diagonal_ = diagonal;
    ready_ = true;
  };

  if (direct_assemblies_left_ > 0) --direct_assemblies_left_;
  if (solver_ == LinearSolver::cholesky || direct_assemblies_left_ > 0) {
    factorise_cholesky(same_structure);
    // The iterative solver's matrix and hierarchy are not kept up with k
    // meanwhile: both are rebuilt when it takes over again.
    sparse_->mirror.clear();
    multigrid_stale_ = solver_ == LinearSolver::multigrid;
  } else {
    start = std::chrono::steady_clock::now();
    auto& symmetric = sparse_->symmetric;
    auto& mirror = sparse_->mirror;
    if (same_structure && mirror.size() == static_cast<std::size_t>(symmetric.nonZeros())) {
      // Both halves from the upper one, entry by entry, into the pattern
      // they already have (what selfadjointView would copy).
      const double* upper = k.valuePtr();
      double* both = symmetric.valuePtr();
      for_each_thread_block(mirror.size(), [&](const ThreadBlock& block) {
        for (int q = block.first; q < block.last; ++q) both[q] = upper[mirror[static_cast<std::size_t>(q)]];
      });
    } else {
      symmetric = k.selfadjointView<Eigen::Upper>();
      mirror.resize(static_cast<std::size_t>(symmetric.nonZeros()));
      for (int i = 0; i < symmetric.rows(); ++i)
        for (int q = symmetric.outerIndexPtr()[i]; q < symmetric.outerIndexPtr()[i + 1]; ++q) {
          const int j = symmetric.innerIndexPtr()[q];
          mirror[static_cast<std::size_t>(q)] = upper_index(std::min(i, j), std::max(i, j));
        }
    }
    bool preconditioned = true;
    if (solver_ == LinearSolver::conjugate_gradients) {
      sparse_->inverse_diagonal = sparse_->symmetric.diagonal().cwiseInverse();  // the Jacobi preconditioner
    } else if (!same_structure || !sparse_->multigrid.built() || multigrid_stale_) {
      // The hierarchy of the last build serves while the structure stands
      // (the nodes have only moved) and the iterations have not grown by
      // half: a preconditioner need only be symmetric positive definite and
      // close to A⁻¹, and its set-up costs about as much as a solve.
      try {
        sparse_->multigrid.build(sparse_->symmetric);
        ++multigrid_builds_;
      } catch (const std::exception&) {  // e.g. a coarsest level that round-off left not positive definite
        preconditioned = false;
      }
      multigrid_baseline_ = 0;
      multigrid_stale_ = false;
    }
    timings_.factorise_s = seconds_since(start);
    cholesky_current_ = false;
    if (!preconditioned) {  // solve this matrix directly, as after a stalled iteration
      factorise_cholesky(same_structure);
      ++timings_.fallbacks;
    }
  }
  remember();
}

void LaplaceSystem::factorise_cholesky(bool same_structure)
{
  auto& k = sparse_->matrix;
  const auto n = static_cast<std::size_t>(k.rows());
  cholmod_sparse a{};
  a.nrow = a.ncol = n;
  a.nzmax = static_cast<std::size_t>(k.nonZeros());
  a.p = k.outerIndexPtr();
  a.i = k.innerIndexPtr();
  a.x = k.valuePtr();
  a.stype = 1;  // upper triangle
  a.itype = CHOLMOD_INT;
  a.xtype = CHOLMOD_REAL;
  a.dtype = CHOLMOD_DOUBLE;
  a.sorted = 1;
  a.packed = 1;

  if (!cholmod_) cholmod_ = std::make_unique<Cholmod>();
  cholmod_common& c = cholmod_->common;
  auto start = std::chrono::steady_clock::now();
  // Compared in place; copied only when it changed (a remesh).
  const bool same_pattern = cholmod_->factor && (same_structure || (pattern_outer_.size() == n + 1 &&
                            pattern_inner_.size() == static_cast<std::size_t>(k.nonZeros()) &&
                            std::equal(pattern_outer_.begin(), pattern_outer_.end(), k.outerIndexPtr()) &&
                            std::equal(pattern_inner_.begin(), pattern_inner_.end(), k.innerIndexPtr())));
  if (!same_pattern) {
    cholmod_->free_factor();
    cholmod_->factor = cholmod_->lib.analyze(&a, &c);
    if (!cholmod_->factor) throw std::runtime_error("LaplaceSystem: CHOLMOD analysis failed (status " + std::to_string(c.status) + ")");
    pattern_outer_.assign(k.outerIndexPtr(), k.outerIndexPtr() + n + 1);
    pattern_inner_.assign(k.innerIndexPtr(), k.innerIndexPtr() + k.nonZeros());
    ++analyses_;
  }
  timings_.analyse_s += seconds_since(start);
  // The BLAS runs on as many threads as the host loops (--threads; one in
  // the Serial build). Left alone, OpenBLAS takes every core whatever the
  // run was given, and its idle threads yield against the run's.
  const int threads = host_threads();
  if (blas_threads() != threads) set_blas_threads(threads);
  start = std::chrono::steady_clock::now();
  cholmod_->lib.factorize(&a, cholmod_->factor, &c);
  timings_.factorise_s += seconds_since(start);
  ++factorisations_;
  if (c.status == CHOLMOD_NOT_POSDEF)
    throw std::runtime_error("LaplaceSystem: the Laplacian is not positive definite at column " + std::to_string(cholmod_->factor->minor) +
                             " (degenerate tetrahedra?)");
  if (c.status < CHOLMOD_OK) throw std::runtime_error("LaplaceSystem: CHOLMOD factorisation failed (status " + std::to_string(c.status) + ")");
  cholesky_current_ = true;
}

std::vector<double> LaplaceSystem::solve(const std::vector<double>& rhs, const std::vector<double>& held_values,
                                         const std::vector<double>& guess)
{
  if (!guess.empty() && guess.size() != rhs.size())
    throw std::invalid_argument("LaplaceSystem::solve: " + std::to_string(guess.size()) + " guesses for " + std::to_string(rhs.size()) + " nodes");
  if (!held_values.empty() && held_values.size() != rhs.size())
    throw std::invalid_argument("LaplaceSystem::solve: " + std::to_string(held_values.size()) + " held values for " +
                                std::to_string(rhs.size()) + " nodes");
  if (rhs.size() != unknown_of_node_.size())
    throw std::invalid_argument("LaplaceSystem::solve: " + std::to_string(rhs.size()) + " values for " +
                                std::to_string(unknown_of_node_.size()) + " nodes");
  std::vector<double> x(rhs.size(), 0.0);
  if (!held_values.empty())
    for (std::size_t i = 0; i < x.size(); ++i)
      if (unknown_of_node_[i] < 0) x[i] = held_values[i];
  if (unknown_node_.empty()) return x;
  const auto start = std::chrono::steady_clock::now();
  std::vector<double> b(unknown_node_.size());
  for (std::size_t u = 0; u < b.size(); ++u) b[u] = rhs[static_cast<std::size_t>(unknown_node_[u])];
  if (!held_values.empty())
    for (std::size_t q = 0; q < held_coupling_row_.size(); ++q)
      b[static_cast<std::size_t>(held_coupling_row_[q])] -= held_coupling_value_[q] * held_values[static_cast<std::size_t>(held_coupling_node_[q])];
  if (solver_ != LinearSolver::cholesky && !cholesky_current_) {
    Eigen::VectorXd start_at = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(b.size()));
    if (!guess.empty())
      for (std::size_t u = 0; u < b.size(); ++u) start_at[static_cast<Eigen::Index>(u)] = guess[static_cast<std::size_t>(unknown_node_[u])];
    const Eigen::Map<const Eigen::VectorXd> right(b.data(), static_cast<Eigen::Index>(b.size()));
    Eigen::VectorXd solution;
    bool converged = false;
    bool fresh_hierarchy = false;  // the first solve with the present hierarchy
    if (solver_ == LinearSolver::multigrid) {
      fresh_hierarchy = multigrid_baseline_ == 0;
      const int n = static_cast<int>(b.size());
      const int limit = sparse_->iteration_limit > 0 ? sparse_->iteration_limit
                        : n <= direct_unknowns       ? stalled_iterations
                                                     : 2 * n;
      solution = std::move(start_at);
      const int iterations = sparse_->multigrid.solve(sparse_->symmetric, right, solution, relative_tolerance, limit, converged);
      timings_.iterations += iterations;
      if (multigrid_baseline_ == 0)
        multigrid_baseline_ = iterations;
      else if (2 * iterations > 3 * multigrid_baseline_ + 4)  // grown by half (and by more than 2): rebuild at the next assembly
        multigrid_stale_ = true;
    } else {
      const int limit = sparse_->iteration_limit > 0 ? sparse_->iteration_limit : 2 * static_cast<int>(b.size());
      const Eigen::VectorXd& inverse_diagonal = sparse_->inverse_diagonal;
      solution = std::move(start_at);
      timings_.iterations += preconditioned_conjugate_gradients(
          sparse_->symmetric, right, solution, relative_tolerance, limit, converged,
          [&](const Eigen::VectorXd& r, Eigen::VectorXd& z) {
            for_each_chunk(r.size(), [&](Eigen::Index first, Eigen::Index last) {
              for (Eigen::Index i = first; i < last; ++i) z[i] = inverse_diagonal[i] * r[i];
            });
          });
    }
    if (converged) {
      for (std::size_t u = 0; u < b.size(); ++u) x[static_cast<std::size_t>(unknown_node_[u])] = solution[static_cast<Eigen::Index>(u)];
      timings_.solve_s += seconds_since(start);
      return x;
    }
    // Not converged within the iteration limit (an ill-conditioned mesh:
    // slivers): factorise this matrix and solve directly, now and for the
    // other solves until the next assembly (and, for a multigrid that
    // stalled with a hierarchy built for this matrix, for the next
    // direct_spell assemblies; a stale one is rebuilt instead).
    factorise_cholesky(false);
    ++timings_.fallbacks;
    if (fresh_hierarchy && static_cast<int>(b.size()) <= direct_unknowns) direct_assemblies_left_ = direct_spell + 1;
  }
  cholmod_dense bd{};
  bd.nrow = b.size();
  bd.ncol = 1;
  bd.nzmax = b.size();
  bd.d = b.size();
  bd.x = b.data();
  bd.xtype = CHOLMOD_REAL;
  bd.dtype = CHOLMOD_DOUBLE;
  cholmod_common& c = cholmod_->common;
  cholmod_dense* solution = cholmod_->lib.solve(CHOLMOD_A, cholmod_->factor, &bd, &c);
  if (!solution) throw std::runtime_error("LaplaceSystem: CHOLMOD solve failed (status " + std::to_string(c.status) + ")");
  const double* values = static_cast<const double*>(solution->x);
  for (std::size_t u = 0; u < b.size(); ++u) x[static_cast<std::size_t>(unknown_node_[u])] = values[u];
  cholmod_->lib.free_dense(&solution, &c);
  timings_.solve_s += seconds_since(start);
  return x;
}

}  // namespace millsim::pfem
