// One PFEM fluid step (solver/pfem/fractional_step: implicit viscous
// predictor, stabilised pressure Poisson, correction, motion) of N = 1e4
// and 1e5 water nodes on a fixed mesh: a cubic lattice of spacing h
// jittered by ±0.2·h, α = 1.3, no-slip walls on the sides and the floor,
// open at the top; the nodes move, so both systems are refactorised every
// step (the symbolic analysis and the multigrid hierarchy are kept, as
// between two remeshes). The pressure Poisson equation by CHOLMOD, by
// Jacobi-preconditioned conjugate gradients or by multigrid-preconditioned
// ones (the default); the viscous predictor always by Jacobi conjugate
// gradients. Counters: the pressure system's assembly, factorisation
// (iterative solvers: the preconditioner) and solve within the step; the
// free surface's p = 0 held, or weak as in the scenes (weak_surface_*).
// PressureSystem: the pressure assembly and solve alone, to 1e6 nodes with
// the iterative solvers (CHOLMOD's factor of 1e6 nodes would not fit), and
// the first assembly's cost (a new pattern: CHOLMOD's analysis, or the
// multigrid hierarchy, as after a remesh). Issue target on 2 cores: one
// full step of 1e5 nodes under 1 s. The full step at 1e6 nodes runs with
// the iterative solvers only (the two Cholesky factors of a 3D mesh that
// size would take tens of GB), one iteration.

#include "geometry/alpha_mesh.hpp"
#include "solver/pfem/fractional_step.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

namespace {

using namespace millsim;

// About `count` water nodes: a cube of jittered lattice nodes, walls on the
// sides and the floor (left on their planes), open at the top.
pfem::FluidNodes water_box(std::int64_t count, double h)
{
  const int n = static_cast<int>(std::lround(std::cbrt(static_cast<double>(count))));
  std::mt19937_64 random(1);
  std::uniform_real_distribution<double> jitter(-0.2 * h, 0.2 * h);
  pfem::FluidNodes nodes;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const bool wall = i == 0 || j == 0 || k == 0 || i == n - 1 || j == n - 1;
        nodes.position.push_back(h * Eigen::Vector3d(i, j, k) +
                                 (wall ? Eigen::Vector3d::Zero() : Eigen::Vector3d(jitter(random), jitter(random), jitter(random))));
        nodes.velocity.push_back(Eigen::Vector3d::Zero());
        nodes.wall.push_back(wall);
      }
  return nodes;
}

// surface_distance: the free surface's condition (FractionalStep::
// set_free_surface_distance; 0: p held there, 0.5: the scenes' weak one).
void FluidStep(benchmark::State& state, pfem::LinearSolver pressure_solver, double surface_distance)
{
  const double h = 1e-3;
  pfem::FluidNodes nodes = water_box(state.range(0), h);
  const geometry::AlphaMesh mesh = geometry::alpha_mesh(nodes.position, std::vector<double>(nodes.size(), h), 1.3);
  const pfem::Fluid water = pfem::Fluid::newtonian(1000.0, 1.052e-3);
  pfem::FractionalStep step(pressure_solver);
  step.set_free_surface_distance(surface_distance);
  step.advance(nodes, mesh, water, Eigen::Vector3d(0, 0, -9.81), 1e-4);  // the first pressure and the analyses
  double assemble = 0, factorise = 0, solve = 0;
  for (auto _ : state) {
    const pfem::FluidStepReport report = step.advance(nodes, mesh, water, Eigen::Vector3d(0, 0, -9.81), 1e-4);
    assemble += report.assemble_s;
    factorise += report.factorise_s;
    solve += report.solve_s;
  }
  const double steps = static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(nodes.size()));
  state.counters["nodes"] = static_cast<double>(nodes.size());
  state.counters["tetrahedra"] = static_cast<double>(mesh.tetrahedra.size());
  state.counters["pressure_assemble_s"] = assemble / steps;
  state.counters["pressure_factorise_s"] = factorise / steps;
  state.counters["pressure_solve_s"] = solve / steps;
}

// The pressure system alone: assembly (into the stored pattern, the nodes
// moved by 1e-9·h between calls so that nothing is reused but the pattern)
// and one solve, p = 0 held on the open top, a right-hand side of ones.
void PressureSystem(benchmark::State& state, pfem::LinearSolver solver)
{
  const double h = 1e-3;
  pfem::FluidNodes nodes = water_box(state.range(0), h);
  const geometry::AlphaMesh mesh = geometry::alpha_mesh(nodes.position, std::vector<double>(nodes.size(), h), 1.3);
  std::vector<char> held(nodes.size(), 0);
  for (std::size_t a = 0; a < nodes.size(); ++a) held[a] = mesh.on_boundary[a] && !nodes.wall[a];
  const std::vector<double> rhs(nodes.size(), 1.0);
  pfem::LaplaceSystem system(solver);
  system.assemble(nodes.position, mesh.tetrahedra, held);  // the pattern (and CHOLMOD's analysis, or the multigrid hierarchy)
  const double first_assembly = system.last_timings().assemble_s + system.last_timings().analyse_s + system.last_timings().factorise_s;
  double assemble = 0, solve = 0;
  long long iterations = 0;
  for (auto _ : state) {
    nodes.position[0].x() += 1e-9 * h;
    system.assemble(nodes.position, mesh.tetrahedra, held);
    benchmark::DoNotOptimize(system.solve(rhs).data());
    assemble += system.last_timings().assemble_s + system.last_timings().factorise_s;
    solve += system.last_timings().solve_s;
    iterations += system.last_timings().iterations;
  }
  const double calls = static_cast<double>(state.iterations());
  state.counters["nodes"] = static_cast<double>(nodes.size());
  state.counters["assemble_and_factorise_s"] = assemble / calls;
  state.counters["solve_s"] = solve / calls;
  state.counters["cg_iterations"] = static_cast<double>(iterations) / calls;
  state.counters["first_assembly_s"] = first_assembly;  // with a new pattern, as after a remesh
}

BENCHMARK_CAPTURE(PressureSystem, cholesky, pfem::LinearSolver::cholesky)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(PressureSystem, conjugate_gradients, pfem::LinearSolver::conjugate_gradients)
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_CAPTURE(PressureSystem, multigrid, pfem::LinearSolver::multigrid)
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_CAPTURE(FluidStep, pressure_cholesky, pfem::LinearSolver::cholesky, 0.0)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(FluidStep, pressure_conjugate_gradients, pfem::LinearSolver::conjugate_gradients, 0.0)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(FluidStep, pressure_conjugate_gradients_one_step, pfem::LinearSolver::conjugate_gradients, 0.0)
    ->Arg(1000000)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(FluidStep, pressure_multigrid_one_step, pfem::LinearSolver::multigrid, 0.0)
    ->Arg(1000000)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(FluidStep, weak_surface_multigrid, pfem::LinearSolver::multigrid, 0.5)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(FluidStep, weak_surface_conjugate_gradients, pfem::LinearSolver::conjugate_gradients, 0.5)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
