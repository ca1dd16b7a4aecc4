// One PFEM remesh (geometry/alpha_mesh: Delaunay tetrahedralisation + alpha
// filter + boundary faces) of N = 1e4 to 1e6 fluid nodes, with CGAL's
// sequential insertion and with its parallel (TBB) insertion on every core.
// The nodes: a cubic lattice of spacing h jittered by ±0.2·h (as fluid nodes
// are after moving), α = 1.3. Issue target on 2 cores: 1e5 nodes under 0.5 s.

#include "geometry/alpha_mesh.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

namespace {

using millsim::geometry::DelaunayThreads;

std::vector<Eigen::Vector3d> jittered_lattice(std::int64_t count, double h)
{
  const int n = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(count))));
  std::mt19937_64 random(1);
  std::uniform_real_distribution<double> jitter(-0.2 * h, 0.2 * h);
  std::vector<Eigen::Vector3d> nodes;
  nodes.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n && static_cast<std::int64_t>(nodes.size()) < count; ++i)
        nodes.push_back(h * Eigen::Vector3d(i, j, k) + Eigen::Vector3d(jitter(random), jitter(random), jitter(random)));
  return nodes;
}

void Remesh(benchmark::State& state, DelaunayThreads threads)
{
  if (threads == DelaunayThreads::all && !millsim::geometry::parallel_delaunay_available()) {
    state.SkipWithError("this build has no TBB");
    return;
  }
  const double h = 1e-3;
  const auto nodes = jittered_lattice(state.range(0), h);
  const std::vector<double> spacing(nodes.size(), h);
  long long kept = 0, delaunay = 0;
  for (auto _ : state) {
    const auto mesh = millsim::geometry::alpha_mesh(nodes, spacing, 1.3, threads);
    kept = static_cast<long long>(mesh.tetrahedra.size());
    delaunay = mesh.delaunay_tetrahedra;
    benchmark::DoNotOptimize(mesh.boundary_faces.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["nodes"] = static_cast<double>(nodes.size());
  state.counters["tetrahedra_per_node"] = static_cast<double>(kept) / static_cast<double>(nodes.size());
  state.counters["dropped_by_alpha"] = static_cast<double>(delaunay - kept);
}

BENCHMARK_CAPTURE(Remesh, sequential, DelaunayThreads::one)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(Remesh, parallel, DelaunayThreads::all)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
