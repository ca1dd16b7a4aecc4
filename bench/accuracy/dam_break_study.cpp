// The dam break of Martin & Moyce (1952), VALIDATION.md §5, as an accuracy
// study of the PFEM fluid: a water column of width a and height 2a released
// against a wall at t = 0 spreads along the floor; its surge front Z = x/a
// against T = t·√(2g/a). Plane flow: a slab three nodes thick between
// free-slip planes. The time origin is the release (T = 0 when the column
// starts from rest with its hydrostatic pressure); no shift is applied.
//
// Usage: dam_break_study [CELLS]   (nodes across the column width, default 10)
// Prints a CSV table: T, Z, Martin & Moyce's Z, relative error, and a
// summary line with steps, meshes, merged nodes and the volume change.

#include "solver/pfem/fluid_domain.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace millsim::pfem {
namespace {
struct DamBreak {
  double a;  // m, column width
  int cells;  // across the column width
};

// Nodes of the column, spacing h = a/cells, three layers y = 0, h, 2h. The
// floor and the back wall are free-slip (the experiment's boundary layers
// are far thinner than a cell; no slip at this resolution would drag the
// whole one-cell-thick surge tongue), and so are the planes y = 0 and 2h:
// the floor and back-wall nodes slide along them (two slip planes at their
// edges), and the corner line where the floor meets the wall is held.
FluidNodes dam_break_nodes(const DamBreak& setup)
{
  const int n = setup.cells;
  const double h = setup.a / n;
  FluidNodes nodes;
  const Eigen::Vector3d none(0, 0, 0), floor(0, 0, 1), back(1, 0, 0), side(0, 1, 0);
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k <= 2 * n; ++k)
      for (int i = 0; i <= n; ++i) {
        nodes.position.push_back(h * Eigen::Vector3d(i, j, k));
        nodes.velocity.push_back(Eigen::Vector3d::Zero());
        nodes.wall.push_back(i == 0 && k == 0);
        std::vector<Eigen::Vector3d> normals;
        if (j == 0 || j == 2) normals.push_back(side);
        if (k == 0) normals.push_back(floor);
        if (i == 0) normals.push_back(back);
        nodes.slip_normal.push_back(normals.size() > 0 ? normals[0] : none);
        nodes.second_slip_normal.push_back(normals.size() > 1 ? normals[1] : none);
      }
  return nodes;
}

struct FrontHistory {
  std::vector<double> time, front;  // s, m
  double initial_volume = 0, largest_volume_change = 0, remesh_volume_change = 0;
  long long removed_nodes = 0, added_nodes = 0;
  int steps = 0, remeshes = 0;
};

FrontHistory run_dam_break(const DamBreak& setup, double end_time)
{
  const double h = setup.a / setup.cells;
  FluidNodes start = dam_break_nodes(setup);
  const std::size_t count = start.size();
  FluidDomain water(std::move(start), std::vector<double>(count, h), Fluid::newtonian(1000.0, 1.052e-3));
  const Eigen::Vector3d gravity(0, 0, -9.81);
  FrontHistory history;
  history.initial_volume = water.volume();
  auto front = [&] {
    double x = 0;
    for (std::size_t a = 0; a < water.nodes().size(); ++a)
      if (water.mesh().in_fluid[a]) x = std::max(x, water.nodes().position[a].x());
    return x;
  };
  double time = 0, dt = std::min(1e-3, 0.5 * water.limits().stable_step());
  history.time.push_back(0);
  history.front.push_back(front());
  while (time < end_time) {
    const FluidDomainReport report = water.advance(dt, gravity);
    time += dt;
    ++history.steps;
    history.time.push_back(time);
    history.front.push_back(front());
    history.remesh_volume_change += report.remesh_volume_change;
    history.largest_volume_change = std::max(history.largest_volume_change, std::abs(report.volume / history.initial_volume - 1));
    dt = std::min(1e-3, 0.5 * report.step.stable_step());
  }
  history.remeshes = water.remeshes();
  history.removed_nodes = water.removed_nodes();
  history.added_nodes = water.added_nodes();
  return history;
}

double front_at(const FrontHistory& history, double t)
{
  for (std::size_t s = 1; s < history.time.size(); ++s)
    if (history.time[s] >= t) {
      const double w = (t - history.time[s - 1]) / (history.time[s] - history.time[s - 1]);
      return (1 - w) * history.front[s - 1] + w * history.front[s];
    }
  return history.front.back();
}

}  // namespace
}  // namespace millsim::pfem

int main(int argc, char** argv)
{
  using namespace millsim::pfem;
  const int cells = argc > 1 ? std::atoi(argv[1]) : 10;
  if (cells < 2) {
    std::fprintf(stderr, "dam_break_study: CELLS must be an integer of at least 2, got '%s'\n", argv[1]);
    return 2;
  }
  const DamBreak setup{0.05715, cells};
  const double scale = std::sqrt(2 * 9.81 / setup.a);  // T = t·scale
  const std::vector<double> T{0.41, 0.84, 1.19, 1.43, 1.63, 1.82, 1.97, 2.20, 2.32, 2.50, 2.64, 2.82, 2.96};
  const std::vector<double> Z{1.11, 1.22, 1.44, 1.67, 1.89, 2.11, 2.33, 2.56, 2.78, 3.00, 3.22, 3.44, 3.67};
  const FrontHistory history = run_dam_break(setup, T.back() / scale);
  std::printf("T,Z,Z_martin_moyce,relative_error\n");
  for (std::size_t q = 0; q < T.size(); ++q) {
    const double z = front_at(history, T[q] / scale) / setup.a;
    std::printf("%.2f,%.4f,%.2f,%.4f\n", T[q], z, Z[q], z / Z[q] - 1);
  }
  std::printf("# cells %d: %d steps, %d meshes, %lld nodes merged, %lld added, largest volume change %.4f, of it by remeshing %.4f\n", cells,
              history.steps, history.remeshes, history.removed_nodes, history.added_nodes, history.largest_volume_change,
              history.remesh_volume_change / history.initial_volume);
  return 0;
}
