// The dam break of Martin & Moyce (1952), VALIDATION.md §5, as an accuracy
// study of the PFEM fluid: a water column of width a and height 2a released
// against a wall at t = 0 spreads along the floor; its surge front Z = x/a
// against T = t·√(2g/a). Plane flow: a slab three nodes thick between
// free-slip planes. The time step adapts: min(1 ms, half the convective
// limit). The time origin is the release (T = 0 when the column
// starts from rest with its hydrostatic pressure); --time-shift DT adds
// columns that compare the run's Z at T − DT with the experiment's at T,
// and its column height at τ − DT/√2 (VALIDATION.md §5: the experiment's
// origin is uncertain, studies shift by 0.1–0.2).
//
// Usage: dam_break_study [CELLS] [--volume-correction] [--held-surface] [--layers N] [--no-slip-floor] [--time-shift DT] [--height-csv FILE]
// CELLS: nodes across the column width (default 10); --volume-correction
// holds the volume (FluidDomainSettings); --held-surface holds p = 0 at the
// free-surface nodes instead of the scene's weak condition
// (fluid.free_surface_distance 0.5); --layers: node layers across the slab
// (default 3); --no-slip-floor makes the floor a no-slip wall; --height-csv
// writes the residual column's height against Martin & Moyce's to FILE.
// Prints a CSV table: T, Z, Martin & Moyce's Z, relative error (and the
// shifted Z and its error with --time-shift), and a
// summary line with steps, meshes, merged nodes and the volume change.

#include "solver/pfem/fluid_box.hpp"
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
  bool volume_correction;  // FluidDomainSettings::volume_correction
  bool held_surface;       // FluidDomainSettings::free_surface_distance = 0
  int layers;              // across the slab
  double time_shift;       // ΔT, in units of T: the run's Z(T − ΔT) is compared with the experiment's Z(T)
  bool no_slip_floor;      // the floor z = 0 no slip, the other faces free slip
};

// The column's nodes, spacing h = a/cells, three layers y = 0, h, 2h (or
// `layers`), in the box [0, 5a] × [0, 2h] × [0, 3a] whose faces are free-slip walls, as
// scenes/verify/dam_break.toml builds it: the floor and the back wall
// (the experiment's boundary layers are far thinner than a cell;
// --no-slip-floor makes the floor no slip, docs/pfem.md compares the two)
// and the planes y = 0 and 2h that make the flow plane. A node that
// reaches a face is kept on it (FluidWallPlane). Interior nodes are
// smoothed as the scene's are.
FluidDomain dam_break_water(const DamBreak& setup)
{
  const double a = setup.a, h = a / setup.cells, width = (setup.layers - 1) * h;
  FluidNodes nodes = fluid_box_nodes(Eigen::Vector3d::Zero(), Eigen::Vector3d(a, width, 2 * a), h, Eigen::Vector3d::Zero());
  FluidDomainSettings settings;
  settings.drop_wall_tetrahedra = false;  // the walls are a box around the fluid
  settings.smoothing = 0.3;               // the scene's default (fluid.smoothing)
  settings.volume_correction = setup.volume_correction;
  settings.free_surface_distance = setup.held_surface ? 0.0 : 0.5;  // the scene's default (fluid.free_surface_distance)
  const Eigen::Vector3d upper(5 * a, width, 3 * a);
  settings.walls = box_walls(Eigen::Vector3d::Zero(), upper, true);
  settings.walls[4].slip = !setup.no_slip_floor;  // box_walls: x, y, z, lower face first
  const std::size_t count = nodes.size();
  return FluidDomain(std::move(nodes), std::vector<double>(count, h), Fluid::newtonian(1000.0, 1.052e-3), settings);
}

struct FrontHistory {
  std::vector<double> time, front, height;  // s, m, m (the column's height at the back wall)
  double initial_volume = 0, largest_volume_change = 0, remesh_volume_change = 0;
  long long removed_nodes = 0, added_nodes = 0;
  int steps = 0, remeshes = 0;
};

FrontHistory run_dam_break(const DamBreak& setup, double end_time)
{
  FluidDomain water = dam_break_water(setup);
  const Eigen::Vector3d gravity(0, 0, -9.81);
  FrontHistory history;
  history.initial_volume = water.volume();
  auto front = [&] {
    double x = 0;
    for (std::size_t a = 0; a < water.nodes().size(); ++a)
      if (water.mesh().in_fluid[a]) x = std::max(x, water.nodes().position[a].x());
    return x;
  };
  // The residual column: the highest fluid node on the back wall x = 0
  // (within a hundredth of a spacing: nodes there are kept on it).
  const double on_wall = 0.01 * setup.a / setup.cells;
  auto height = [&] {
    double z = 0;
    for (std::size_t a = 0; a < water.nodes().size(); ++a)
      if (water.mesh().in_fluid[a] && water.nodes().position[a].x() < on_wall) z = std::max(z, water.nodes().position[a].z());
    return z;
  };
  double time = 0, dt = std::min(1e-3, 0.5 * water.limits().stable_step());
  history.time.push_back(0);
  history.front.push_back(front());
  history.height.push_back(height());
  while (time < end_time) {
    const FluidDomainReport report = water.advance(dt, gravity);
    time += dt;
    ++history.steps;
    history.time.push_back(time);
    history.front.push_back(front());
    history.height.push_back(height());
    history.remesh_volume_change += report.remesh_volume_change;
    history.largest_volume_change = std::max(history.largest_volume_change, std::abs(report.volume / history.initial_volume - 1));
    dt = std::min(1e-3, 0.5 * report.step.stable_step());
  }
  history.remeshes = water.remeshes();
  history.removed_nodes = water.removed_nodes();
  history.added_nodes = water.added_nodes();
  return history;
}

// The value of `series` (one entry per history.time) at time t, linear in between.
double value_at(const FrontHistory& history, const std::vector<double>& series, double t)
{
  if (t <= 0) return series.front();  // before the release: at rest
  for (std::size_t s = 1; s < history.time.size(); ++s)
    if (history.time[s] >= t) {
      const double w = (t - history.time[s - 1]) / (history.time[s] - history.time[s - 1]);
      return (1 - w) * series[s - 1] + w * series[s];
    }
  return series.back();
}

}  // namespace
}  // namespace millsim::pfem

int main(int argc, char** argv)
{
  using namespace millsim::pfem;
  DamBreak setup{0.05715, 10, false, false, 3, 0.0, false};
  std::string height_csv;
  bool good = true;
  for (int k = 1; k < argc && good; ++k) {
    const std::string arg = argv[k];
    if (arg == "--volume-correction")
      setup.volume_correction = true;
    else if (arg == "--held-surface")
      setup.held_surface = true;
    else if (arg == "--height-csv" && k + 1 < argc)
      height_csv = argv[++k];
    else if (arg == "--no-slip-floor")
      setup.no_slip_floor = true;
    else if (arg == "--time-shift" && k + 1 < argc)
      good = std::isfinite(setup.time_shift = std::atof(argv[++k]));
    else if (arg == "--layers" && k + 1 < argc)
      good = (setup.layers = std::atoi(argv[++k])) >= 2;
    else if (k == 1)
      good = (setup.cells = std::atoi(argv[k])) >= 2;
    else
      good = false;
  }
  if (!good) {
    std::fprintf(stderr,
                 "usage: dam_break_study [CELLS] [--volume-correction] [--held-surface] [--layers N] [--no-slip-floor] [--time-shift DT] [--height-csv FILE]   (CELLS: "
                 "an integer of at least 2, default 10; N: at least 2, default 3)\n");
    return 2;
  }
  const int cells = setup.cells;
  const double scale = std::sqrt(2 * 9.81 / setup.a);  // T = t·scale
  const std::vector<double> T{0.41, 0.84, 1.19, 1.43, 1.63, 1.82, 1.97, 2.20, 2.32, 2.50, 2.64, 2.82, 2.96};
  const std::vector<double> Z{1.11, 1.22, 1.44, 1.67, 1.89, 2.11, 2.33, 2.56, 2.78, 3.00, 3.22, 3.44, 3.67};
  const FrontHistory history = run_dam_break(setup, T.back() / scale);
  // With a shift, two more columns: the run's Z at T − ΔT and its error.
  const bool shifted = setup.time_shift != 0;
  std::printf("T,Z,Z_martin_moyce,relative_error%s\n", shifted ? ",Z_shifted,relative_error_shifted" : "");
  for (std::size_t q = 0; q < T.size(); ++q) {
    const double z = value_at(history, history.front, T[q] / scale) / setup.a;
    std::printf("%.2f,%.4f,%.2f,%.4f", T[q], z, Z[q], z / Z[q] - 1);
    if (shifted) {
      const double z_shifted = value_at(history, history.front, (T[q] - setup.time_shift) / scale) / setup.a;
      std::printf(",%.4f,%.4f", z_shifted, z_shifted / Z[q] - 1);
    }
    std::printf("\n");
  }
  if (!height_csv.empty()) {
    // The residual column H = h/(2a) against τ = t·√(g/a) (VALIDATION.md §5).
    const std::vector<double> tau{0.56, 0.77, 0.93, 1.08, 1.28, 1.46, 1.66, 1.84, 2.00};
    const std::vector<double> H{0.94, 0.89, 0.83, 0.78, 0.72, 0.67, 0.61, 0.56, 0.50};
    std::FILE* file = std::fopen(height_csv.c_str(), "w");
    if (!file) {
      std::fprintf(stderr, "dam_break_study: cannot write %s\n", height_csv.c_str());
      return 1;
    }
    // The same shift in τ: ΔT/√2 (T = √2·τ).
    const double tau_shift = setup.time_shift / std::sqrt(2.0), tau_scale = std::sqrt(9.81 / setup.a);  // τ = t·tau_scale
    std::fprintf(file, "tau,H,H_martin_moyce,relative_error%s\n", shifted ? ",H_shifted,relative_error_shifted" : "");
    for (std::size_t q = 0; q < tau.size(); ++q) {
      const double h = value_at(history, history.height, tau[q] / tau_scale) / (2 * setup.a);
      std::fprintf(file, "%.2f,%.4f,%.2f,%.4f", tau[q], h, H[q], h / H[q] - 1);
      if (shifted) {
        const double h_shifted = value_at(history, history.height, (tau[q] - tau_shift) / tau_scale) / (2 * setup.a);
        std::fprintf(file, ",%.4f,%.4f", h_shifted, h_shifted / H[q] - 1);
      }
      std::fprintf(file, "\n");
    }
    std::fclose(file);
  }
  std::printf("# cells %d: %d steps, %d meshes, %lld nodes merged, %lld added, largest volume change %.4f, of it by remeshing %.4f\n", cells,
              history.steps, history.remeshes, history.removed_nodes, history.added_nodes, history.largest_volume_change,
              history.remesh_volume_change / history.initial_volume);
  return 0;
}
