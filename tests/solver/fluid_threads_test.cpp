// The fluid step's element loops and assemblies run on every OpenMP thread
// with the serial sums to the bit (solver/pfem/thread_blocks.hpp): each
// node and matrix entry receives its terms in the order of one thread. So
// steps on one thread and on two must agree exactly, not to a tolerance:
// any difference means a sum changed its order (or a race).

#include "kernels/types.hpp"
#include "solver/pfem/blas_threads.hpp"
#include "solver/pfem/fractional_step.hpp"
#include "solver/pfem/laplace_system.hpp"
#include "solver/pfem/thread_blocks.hpp"
#include "solver/pfem/vector_kernels.hpp"
#include "tests/verification/fluid_lattice.hpp"

#include <gtest/gtest.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <cmath>
#include <random>

namespace millsim::pfem {
namespace {

// A 17³ lattice (4 913 nodes: above the size from which the loops split
// between threads) of jittered nodes of the Cross slurry, no-slip walls on the sides and
// the floor, open at the top; the lower half fixed (Eulerian, so that the
// convection and its stabilisation run), the rest moving; a swirl of up to
// 1 cm/s.
FluidNodes swirling_box()
{
  const int n = 17;
  const double h = 1e-3;
  testing::FluidLattice lattice({n, n, n}, h);
  FluidNodes nodes = lattice.nodes;
  nodes.fixed.assign(nodes.size(), 0);
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> jitter(-0.2 * h, 0.2 * h);
  for (std::size_t a = 0; a < nodes.size(); ++a) {
    const testing::LatticeNode p = lattice.at(a);
    const bool wall = p.i == 0 || p.j == 0 || p.k == 0 || p.i == n - 1 || p.j == n - 1;
    nodes.wall[a] = wall;
    nodes.fixed[a] = p.k < n / 2;
    if (wall) continue;
    nodes.position[a] += Eigen::Vector3d(jitter(random), jitter(random), jitter(random));
    const Eigen::Vector3d x = nodes.position[a] / (n * h);
    nodes.velocity[a] = 0.01 * Eigen::Vector3d(std::sin(M_PI * x.y()), std::sin(M_PI * x.z()), std::sin(M_PI * x.x()));
  }
  return nodes;
}

FluidNodes three_steps(int threads)
{
#ifdef _OPENMP
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
#endif
  FluidNodes nodes = swirling_box();
  const geometry::AlphaMesh mesh = geometry::alpha_mesh(nodes.position, std::vector<double>(nodes.size(), 1e-3), 1.3);
  FractionalStep step;
  step.set_free_surface_distance(0.5);  // the scenes' weak free surface
  for (int s = 0; s < 3; ++s)
    step.advance(nodes, mesh, Fluid::cross(1480, 1.498, 0.006, 0.579, 1.331), Eigen::Vector3d(0, 0, -9.81), 1e-4);
#ifdef _OPENMP
  omp_set_num_threads(before);
#endif
  return nodes;
}

TEST(FluidThreads, ThreeStepsOnOneThreadAndOnTwoAgreeToTheBit)
{
#ifndef _OPENMP
  GTEST_SKIP() << "a build without OpenMP has one thread only";
#endif
  const FluidNodes one = three_steps(1), two = three_steps(2);
  const FluidNodes start = swirling_box();
  ASSERT_EQ(one.size(), two.size());
  std::size_t moved = 0, pressed = 0;
  for (std::size_t a = 0; a < one.size(); ++a) {
    EXPECT_EQ(one.position[a], two.position[a]) << "node " << a;
    EXPECT_EQ(one.velocity[a], two.velocity[a]) << "node " << a;
    EXPECT_EQ(one.pressure[a], two.pressure[a]) << "node " << a;
    moved += one.position[a] != start.position[a];
    pressed += one.pressure[a] != 0;
  }
  // Guards against agreeing on a fluid where nothing happens.
  EXPECT_GT(moved, one.size() / 4);
  EXPECT_GT(pressed, one.size() / 2);
}

// The iterative solvers' passes (vector_kernels.hpp): a sum is the one its
// definition gives (each chunk of rows summed in order, then the chunks in
// order), at one thread and at three; a row product is Eigen's product to
// the bit (both sum a row in the order stored). 10 007 rows: ten chunks and
// a part, so the threads split them.
TEST(FluidThreads, ChunkedSumsAndRowProductsDoNotDependOnTheThreadCount)
{
  const Eigen::Index n = 10007;
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> value(-1, 1);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = value(random);
  std::vector<Eigen::Triplet<double>> entries;
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 12; ++k)
      entries.emplace_back(static_cast<int>(i), static_cast<int>((i + 37 * k * k + 1) % n), value(random));
  Eigen::SparseMatrix<double, Eigen::RowMajor, int> a(n, n);
  a.setFromTriplets(entries.begin(), entries.end());
  a.makeCompressed();

  double defined = 0;  // the definition, on one thread
  for (Eigen::Index first = 0; first < n; first += vector_chunk_rows) {
    double chunk = 0;
    for (Eigen::Index i = first; i < std::min(n, first + vector_chunk_rows); ++i) chunk += v[i] * v[i];
    defined += chunk;
  }
  const Eigen::VectorXd eigen = a * v;
  auto square_sum = [&] {
    return sum_over_chunks(n, [&](Eigen::Index first, Eigen::Index last) {
      double sum = 0;
      for (Eigen::Index i = first; i < last; ++i) sum += v[i] * v[i];
      return sum;
    });
  };
  std::vector<double> fused;  // Σ v_i·(A·v)_i at each thread count
  for (const int threads : {1, 3}) {
#ifdef _OPENMP
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
#endif
    EXPECT_EQ(square_sum(), defined) << threads << " threads";
    Eigen::VectorXd product(n);
    for_each_row_product(a, v, [&](Eigen::Index i, double av) { product[i] = av; });
    EXPECT_EQ(product, eigen) << threads << " threads";
    fused.push_back(sum_of_row_products(a, v, [&](Eigen::Index i, double av) { return v[i] * av; }));
#ifdef _OPENMP
    omp_set_num_threads(before);
#endif
  }
  EXPECT_EQ(fused[0], fused[1]);
  // The same sum in Eigen's order: they differ by round-off only, about
  // √n·ε·Σ|v_i·(A·v)_i| ≈ 100 · 1.1e-16 · 3e4 ≈ 3e-10 (|v_i| ≤ 1, 12 terms a
  // row); the bound 1e-12·n = 1e-8 leaves thirty times that.
  EXPECT_NEAR(fused[0], v.dot(eigen), 1e-12 * n);
}

// The host loops take the kernels' thread count: one in the Serial build,
// whatever OMP_NUM_THREADS says (the Serial suite runs two tests at a time;
// with both cores' worth of threads each, its fluid tests spun against each
// other for ten to thirty times their time), the Kokkos threads in the
// OpenMP build. (On a one-core machine the Serial case cannot tell.)
TEST(FluidThreads, HostLoopsRunOnTheKernelsThreadCount)
{
#if defined(MILLSIM_EXECUTION_SPACE_SERIAL)
  EXPECT_EQ(host_threads(), 1);
#elif defined(MILLSIM_EXECUTION_SPACE_OPENMP)
  EXPECT_EQ(host_threads(), execution_space_concurrency());
#endif
  EXPECT_EQ(host_threads(), host_loop_threads());
}

// CHOLMOD's factorisation runs the BLAS on the host loops' thread count,
// whatever count the BLAS had before: OpenBLAS's own report after one
// factorisation, the BLAS set to one thread more than the host loops first.
TEST(FluidThreads, CholeskyRunsTheBlasOnTheHostLoopsThreadCount)
{
  if (blas_threads() == 0) GTEST_SKIP() << "the BLAS loaded is not OpenBLAS: its threads are its own";
  const int other = host_threads() + 1;
  ASSERT_TRUE(set_blas_threads(other));
  ASSERT_EQ(blas_threads(), other);  // OpenBLAS took the count
  FluidNodes nodes = swirling_box();
  const geometry::AlphaMesh mesh = geometry::alpha_mesh(nodes.position, std::vector<double>(nodes.size(), 1e-3), 1.3);
  std::vector<char> held(nodes.size(), 0);
  held[0] = 1;
  LaplaceSystem system(LinearSolver::cholesky);
  system.assemble(nodes.position, mesh.tetrahedra, held);
  EXPECT_EQ(blas_threads(), host_threads());
  EXPECT_EQ(system.factorisations(), 1);
}

}  // namespace
}  // namespace millsim::pfem
