// The P1 tetrahedron and the pressure Poisson solve of the PFEM
// (solver/pfem): shape-function gradients against their closed form, and the
// Laplacian solve against a manufactured solution with its second-order
// convergence (VALIDATION.md's flows build on this solve).

#include "geometry/alpha_mesh.hpp"
#include "solver/pfem/p1_tetrahedron.hpp"
#include "solver/pfem/cholmod_library.hpp"
#include "solver/pfem/laplace_system.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

namespace millsim::pfem {
namespace {

TEST(P1Tetrahedron, ReferenceTetrahedronAndLinearFields)
{
  const P1Tetrahedron unit = p1_tetrahedron({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1)});
  // The reference tetrahedron's volume and gradients are exact in binary
  // but for the inversion's rounding: 4 ulp (DOUBLE_EQ) and Eigen's
  // isApprox (relative 1e-12).
  EXPECT_DOUBLE_EQ(unit.volume, 1.0 / 6);
  EXPECT_TRUE(unit.gradient.row(0).isApprox(Eigen::RowVector3d(-1, -1, -1)));
  EXPECT_TRUE(unit.gradient.row(1).isApprox(Eigen::RowVector3d(1, 0, 0)));
  // Any tetrahedron: Σ_a f(x_a)·∇N_a is the gradient of a linear f exactly,
  // and V = |(x1 − x0)·((x2 − x0) × (x3 − x0))|/6.
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    std::array<Eigen::Vector3d, 4> x;
    for (auto& p : x) p = Eigen::Vector3d(u(random), u(random), u(random));
    if ((x[1] - x[0]).dot((x[2] - x[0]).cross(x[3] - x[0])) < 0) std::swap(x[2], x[3]);
    const P1Tetrahedron t = p1_tetrahedron(x);
    const Eigen::Vector3d g(0.3, -1.7, 2.2);
    Eigen::RowVector3d reproduced = Eigen::RowVector3d::Zero();
    for (int a = 0; a < 4; ++a) reproduced += (g.dot(x[a]) + 5.0) * t.gradient.row(a);
    // Round-off of inverting J: 1e-9 even for the flattest of 20 random tetrahedra.
    EXPECT_LT((reproduced.transpose() - g).norm(), 1e-9 * g.norm()) << trial;
    // The determinant of J and the triple product add the same six products
    // of edge components (each below 2³ = 8: the nodes lie in [−1, 1]³) in
    // another grouping: they differ by round-off of those terms over 6, of
    // order 1e-15; 1e-14 is a margin over it.
    EXPECT_NEAR(t.volume, (x[1] - x[0]).dot((x[2] - x[0]).cross(x[3] - x[0])) / 6, 1e-14);
  }
}

struct CubeMesh {
  std::vector<Eigen::Vector3d> nodes;
  geometry::AlphaMesh mesh;
};

// The unit cube as a lattice of n × n × n nodes.
CubeMesh unit_cube(int n)
{
  CubeMesh c;
  const double h = 1.0 / (n - 1);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) c.nodes.push_back(h * Eigen::Vector3d(i, j, k));
  c.mesh = geometry::alpha_mesh(c.nodes, std::vector<double>(c.nodes.size(), h), 1.2);
  return c;
}

// −∇²p = 3π²·p for p = sin πx · sin πy · sin πz, which vanishes on the cube's
// faces: the load Σ_e ∫ f N_a with f interpolated (consistent mass, V/20·(1 + δ_ab)).
double max_error(int n)
{
  const CubeMesh c = unit_cube(n);
  auto exact = [](const Eigen::Vector3d& x) { return std::sin(M_PI * x.x()) * std::sin(M_PI * x.y()) * std::sin(M_PI * x.z()); };
  std::vector<double> load(c.nodes.size(), 0.0);
  for (const auto& t : c.mesh.tetrahedra) {
    const double volume = p1_tetrahedron({c.nodes[t[0]], c.nodes[t[1]], c.nodes[t[2]], c.nodes[t[3]]}).volume;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) load[t[a]] += volume / 20 * (a == b ? 2 : 1) * 3 * M_PI * M_PI * exact(c.nodes[t[b]]);
  }
  LaplaceSystem poisson;
  poisson.assemble(c.nodes, c.mesh.tetrahedra, c.mesh.on_boundary);
  const std::vector<double> p = poisson.solve(load);
  double error = 0;
  for (std::size_t i = 0; i < p.size(); ++i) error = std::max(error, std::abs(p[i] - exact(c.nodes[i])));
  return error;
}

TEST(LaplaceSystem, ManufacturedSolutionConvergesAtSecondOrder)
{
  const double coarse = max_error(9), fine = max_error(17);  // h = 1/8, 1/16
  std::printf("max nodal error: %.4g at h = 1/8, %.4g at h = 1/16, ratio %.3f\n", coarse, fine, coarse / fine);
  // P1 converges at O(h²): halving h divides the error by 4; 3.5–4.5 allows
  // for the higher-order terms at these resolutions.
  EXPECT_GT(coarse / fine, 3.5) << coarse << " " << fine;
  EXPECT_LT(coarse / fine, 4.5) << coarse << " " << fine;
  // A coarse bound on the size (max |p| = 1): a wrong scale of the stiffness
  // or of the load would give errors of order 1, not a few percent.
  EXPECT_LT(fine, 0.05);
}

TEST(LaplaceSystem, AnalysisIsKeptWhileThePatternIsAndTheRefactorisationIsRight)
{
  CubeMesh c = unit_cube(7);
  std::vector<double> load(c.nodes.size(), 1.0);
  LaplaceSystem poisson;
  poisson.assemble(c.nodes, c.mesh.tetrahedra, c.mesh.on_boundary);
  const std::vector<double> before = poisson.solve(load);
  // Stretching every coordinate by s scales K by s (V by s³, ∇N by 1/s): p by 1/s.
  const double s = 1.3;
  for (auto& x : c.nodes) x *= s;
  poisson.assemble(c.nodes, c.mesh.tetrahedra, c.mesh.on_boundary);
  EXPECT_EQ(poisson.analyses(), 1);
  const std::vector<double> after = poisson.solve(load);
  // Two direct solves of K and s·K: round-off of a 7³ lattice's factor.
  for (std::size_t i = 0; i < before.size(); ++i) EXPECT_NEAR(after[i], before[i] / s, 1e-12 * std::abs(before[i]) + 1e-15) << i;
  // Another set of held nodes: another pattern, analysed again.
  std::vector<char> held = c.mesh.on_boundary;
  held[c.nodes.size() / 2] = 1;
  poisson.assemble(c.nodes, c.mesh.tetrahedra, held);
  EXPECT_EQ(poisson.analyses(), 2);
  EXPECT_EQ(poisson.solve(load)[c.nodes.size() / 2], 0.0);
}

TEST(LaplaceSystem, MultigridHierarchyIsKeptWhileThePatternIsAndTheSolveIsOfTheNewMatrix)
{
  // As above with the multigrid: the stretched cube's matrix is s·K (V by
  // s³, ∇N by 1/s), so p comes back divided by s, to the
  // iteration's 1e-10 (1e-9 of the largest value: the condition number of
  // a 12³ lattice); the hierarchy built before the stretch preconditions the
  // solve after it. Holding one more node builds a new one.
  CubeMesh c = unit_cube(12);
  std::vector<double> load(c.nodes.size(), 1.0);
  LaplaceSystem poisson(LinearSolver::multigrid);
  poisson.assemble(c.nodes, c.mesh.tetrahedra, c.mesh.on_boundary);
  const std::vector<double> before = poisson.solve(load);
  const double s = 1.3;
  for (auto& x : c.nodes) x *= s;
  poisson.assemble(c.nodes, c.mesh.tetrahedra, c.mesh.on_boundary);
  EXPECT_EQ(poisson.multigrid_builds(), 1);
  const std::vector<double> after = poisson.solve(load);
  EXPECT_EQ(poisson.last_timings().fallbacks, 0);
  double scale = 0;
  for (double v : before) scale = std::max(scale, std::abs(v));
  for (std::size_t i = 0; i < before.size(); ++i) EXPECT_NEAR(after[i], before[i] / s, 1e-9 * scale) << i;
  // Weights 1000 times larger in one half: the hierarchy of the uniform
  // matrix now takes more than half as many iterations again, and the next
  // assembly builds a new one, though the structure stands.
  std::vector<double> weights(c.mesh.tetrahedra.size(), 1.0);
  for (std::size_t e = 0; e < weights.size(); ++e)
    if (c.nodes[c.mesh.tetrahedra[e][0]].x() < 0.5 * s) weights[e] = 1e3;
  poisson.assemble(c.nodes, c.mesh.tetrahedra, c.mesh.on_boundary, weights);
  poisson.solve(load);
  const long long stale_iterations = poisson.last_timings().iterations;
  poisson.assemble(c.nodes, c.mesh.tetrahedra, c.mesh.on_boundary, weights);
  EXPECT_EQ(poisson.multigrid_builds(), 2);
  poisson.solve(load);
  EXPECT_LT(poisson.last_timings().iterations, stale_iterations);

  const std::size_t inside = (5 * 12 + 5) * 12 + 5;  // node (5, 5, 5)
  ASSERT_FALSE(c.mesh.on_boundary[inside]);
  std::vector<char> held = c.mesh.on_boundary;
  held[inside] = 1;
  poisson.assemble(c.nodes, c.mesh.tetrahedra, held);
  EXPECT_EQ(poisson.multigrid_builds(), 3);
  EXPECT_EQ(poisson.solve(load)[inside], 0.0);
}

TEST(LaplaceSystem, HeldValuesAndTheMassShiftGiveTheClosedForms)
{
  // A linear field is harmonic and P1 holds it exactly: held on the cube's
  // faces at x + 2y + 3z, the interior comes back to round-off (1e-12 of
  // values of order 1). With the shift s·M_L and a constant held on the
  // faces, u = c solves (K + s·M_L)·u = s·M_L·c everywhere (K·c = 0).
  const CubeMesh c = unit_cube(6);
  std::vector<double> held_values(c.nodes.size()), zero(c.nodes.size(), 0.0);
  for (std::size_t i = 0; i < c.nodes.size(); ++i) held_values[i] = c.nodes[i].dot(Eigen::Vector3d(1, 2, 3));
  LaplaceSystem system;
  system.assemble(c.nodes, c.mesh.tetrahedra, c.mesh.on_boundary);
  const std::vector<double> linear = system.solve(zero, held_values);
  for (std::size_t i = 0; i < c.nodes.size(); ++i) EXPECT_NEAR(linear[i], held_values[i], 1e-12) << i;

  const double shift = 250.0, value = 0.7;
  std::vector<double> lumped(c.nodes.size(), 0.0);
  for (const auto& t : c.mesh.tetrahedra) {
    const double volume = p1_tetrahedron({c.nodes[t[0]], c.nodes[t[1]], c.nodes[t[2]], c.nodes[t[3]]}).volume;
    for (int a : t) lumped[a] += volume / 4;
  }
  std::vector<double> rhs(c.nodes.size());
  for (std::size_t i = 0; i < c.nodes.size(); ++i) rhs[i] = shift * lumped[i] * value;
  system.assemble(c.nodes, c.mesh.tetrahedra, c.mesh.on_boundary, {}, shift);
  const std::vector<double> constant = system.solve(rhs, std::vector<double>(c.nodes.size(), value));
  for (std::size_t i = 0; i < c.nodes.size(); ++i) EXPECT_NEAR(constant[i], value, 1e-12) << i;
}

// Whether a shared object whose file name contains `name` is mapped into
// this process (Linux: /proc/self/maps).
bool mapped(const std::string& name)
{
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);)
    if (line.find(name) != std::string::npos) return true;
  return false;
}

TEST(LaplaceSystem, CholmodAndItsBlasAreLoadedByTheFirstFactorisationOnly)
{
  // CHOLMOD is not linked (cholmod_library.hpp): a process that solves
  // with converging iterations only, or no fluid at all, never maps it and
  // the BLAS under it. CTest runs each test in a process of its own; run
  // with the others in one process, an earlier test may have loaded it.
  if (!std::ifstream("/proc/self/maps")) GTEST_SKIP() << "no /proc/self/maps to read the mappings from";
  if (cholmod_library_loaded()) GTEST_SKIP() << "CHOLMOD was loaded by an earlier test in this process";
  ASSERT_FALSE(mapped("libcholmod.so")) << "mapped before any factorisation: linked into the executable";
  // The linear field of HeldValuesAndTheMassShiftGiveTheClosedForms: P1
  // holds it exactly, so the multigrid's 1e-10 relative residual bounds the
  // error (1e-9 of values of order 1) and the Cholesky solve's is round-off.
  const CubeMesh c = unit_cube(6);
  std::vector<double> held_values(c.nodes.size()), zero(c.nodes.size(), 0.0);
  for (std::size_t i = 0; i < c.nodes.size(); ++i) held_values[i] = c.nodes[i].dot(Eigen::Vector3d(1, 2, 3));
  LaplaceSystem iterative(LinearSolver::multigrid);
  iterative.assemble(c.nodes, c.mesh.tetrahedra, c.mesh.on_boundary);
  const std::vector<double> by_multigrid = iterative.solve(zero, held_values);
  ASSERT_EQ(iterative.last_timings().fallbacks, 0);
  for (std::size_t i = 0; i < c.nodes.size(); ++i) EXPECT_NEAR(by_multigrid[i], held_values[i], 1e-9) << i;
  EXPECT_FALSE(mapped("libcholmod.so"));
  EXPECT_FALSE(mapped("libblas.so"));

  LaplaceSystem direct(LinearSolver::cholesky);
  EXPECT_FALSE(mapped("libcholmod.so"));  // not by making the system either
  direct.assemble(c.nodes, c.mesh.tetrahedra, c.mesh.on_boundary);
  EXPECT_TRUE(mapped("libcholmod.so"));
  const std::vector<double> by_cholesky = direct.solve(zero, held_values);
  for (std::size_t i = 0; i < c.nodes.size(); ++i) EXPECT_NEAR(by_cholesky[i], held_values[i], 1e-12) << i;
}

TEST(LaplaceSystem, DiagonalRobinTermGivesTheClosedForm)
{
  // −∇²p = 0 in the unit cube with ∂p/∂n = g on the floor (n = −z: p falls
  // by g per metre upwards), ∂p/∂n = −β·p on the top face and no flux on
  // the sides: p = g/β + g·(1 − z), linear, which P1 holds exactly. Weakly,
  // ∫∇N·∇p + β·∮_top N p = g·∮_floor N: the top's term lumped into the
  // diagonal (exact for p constant on the face), no node held (the
  // diagonal anchors the system). Each of the three solvers, to 1e-10 of
  // values of order 1 (the iterations' relative residual is 1e-10).
  const CubeMesh c = unit_cube(6);
  const double beta = 4.0, g = 0.5;
  std::vector<double> top(c.nodes.size(), 0.0), rhs(c.nodes.size(), 0.0);
  for (const auto& f : c.mesh.boundary_faces) {
    const Eigen::Vector3d &x0 = c.nodes[f[0]], &x1 = c.nodes[f[1]], &x2 = c.nodes[f[2]];
    const double third = 0.5 * (x1 - x0).cross(x2 - x0).norm() / 3;
    const bool on_top = x0.z() > 1 - 1e-12 && x1.z() > 1 - 1e-12 && x2.z() > 1 - 1e-12;
    const bool on_floor = x0.z() < 1e-12 && x1.z() < 1e-12 && x2.z() < 1e-12;
    for (int a : f) {
      if (on_top) top[a] += beta * third;
      if (on_floor) rhs[a] += g * third;
    }
  }
  const std::vector<char> none(c.nodes.size(), 0);
  for (LinearSolver solver : {LinearSolver::cholesky, LinearSolver::conjugate_gradients, LinearSolver::multigrid}) {
    LaplaceSystem system(solver);
    system.assemble(c.nodes, c.mesh.tetrahedra, none, {}, 0, top);
    const std::vector<double> p = system.solve(rhs);
    for (std::size_t i = 0; i < c.nodes.size(); ++i) EXPECT_NEAR(p[i], g / beta + g * (1 - c.nodes[i].z()), 1e-10) << i;
  }
  // Without the diagonal nothing anchors it: refused as singular.
  LaplaceSystem system;
  EXPECT_THROW(system.assemble(c.nodes, c.mesh.tetrahedra, none), std::runtime_error);
}

TEST(LaplaceSystem, IterativeSolvesMatchCholeskyAndFallBackWhenTheyStall)
{
  // The manufactured problem's system solved both ways: the same answer to
  // the iteration's tolerance (relative residual 1e-10; 1e-9 of the O(1)
  // solution allows for the condition number of a 12³ lattice Laplacian,
  // whose 10³ unknowns are more than the multigrid's coarsest level takes
  // directly). With the iteration limit at 2, conjugate gradients (Jacobi
  // or multigrid preconditioned) stall, and the solve must fall back to
  // CHOLMOD and give the direct answer.
  const CubeMesh c = unit_cube(12);
  std::vector<double> rhs(c.nodes.size());
  for (std::size_t i = 0; i < rhs.size(); ++i) rhs[i] = 1 + c.nodes[i].x();
  LaplaceSystem direct;
  direct.assemble(c.nodes, c.mesh.tetrahedra, c.mesh.on_boundary);
  const std::vector<double> expected = direct.solve(rhs);
  double scale = 0;
  for (double v : expected) scale = std::max(scale, std::abs(v));
  for (LinearSolver solver : {LinearSolver::conjugate_gradients, LinearSolver::multigrid}) {
    LaplaceSystem iterative(solver), stalled(solver);
    stalled.set_iteration_limit(2);
    for (LaplaceSystem* system : {&iterative, &stalled}) system->assemble(c.nodes, c.mesh.tetrahedra, c.mesh.on_boundary);
    const std::vector<double> by_iteration = iterative.solve(rhs), by_fallback = stalled.solve(rhs);
    EXPECT_EQ(iterative.last_timings().fallbacks, 0);
    EXPECT_GT(iterative.last_timings().iterations, 2);
    EXPECT_EQ(stalled.last_timings().fallbacks, 1);
    for (std::size_t i = 0; i < rhs.size(); ++i) {
      EXPECT_NEAR(by_iteration[i], expected[i], 1e-9 * scale) << i;
      EXPECT_NEAR(by_fallback[i], expected[i], 1e-12 * scale) << i;  // the same CHOLMOD solve: round-off
    }
  }
}

TEST(LaplaceSystem, FluidWithoutAHeldNodeIsRefusedAsSingular)
{
  const CubeMesh c = unit_cube(4);
  LaplaceSystem poisson;
  try {
    poisson.assemble(c.nodes, c.mesh.tetrahedra, std::vector<char>(c.nodes.size(), 0));
    FAIL() << "a pure Neumann Laplacian was factorised";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("singular"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace millsim::pfem
