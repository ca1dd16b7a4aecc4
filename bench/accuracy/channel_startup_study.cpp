// Accuracy against cost of the PFEM fluid in time and space: the start-up
// of plane Poiseuille flow (water at rest between plates H = 1 cm apart,
// driven from t = 0 by a volume force G = 0.1 N/m³), against its series
// solution
//
//   u(y, t) = G·y·(H − y)/(2μ) − Σ_{k odd} 4·G·H²/(μ·π³·k³) · sin(kπy/H) · exp(−k²π²νt/H²)
//
// at t = 0.1·H²/ν (the flow at about 60% of its steady peak), for several
// cells across the channel and several steps. Prints CSV: cells, steps,
// dt_s, largest error relative to the steady peak, wall time.
//
// Usage: channel_startup_study > docs/pfem-startup-study.csv

#include "geometry/alpha_mesh.hpp"
#include "solver/pfem/fractional_step.hpp"
#include "tests/verification/fluid_lattice.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace {

using namespace millsim;

double series(double y, double t, double height, double force, double mu, double nu)
{
  double u = force * y * (height - y) / (2 * mu);
  for (int k = 1; k < 2000; k += 2)
    u -= 4 * force * height * height / (mu * std::pow(M_PI, 3) * k * k * k) * std::sin(k * M_PI * y / height) *
         std::exp(-k * k * M_PI * M_PI * nu * t / (height * height));
  return u;
}

}  // namespace

int main()
{
  const double height = 0.01, force = 0.1;
  const pfem::Fluid water = pfem::Fluid::newtonian(1000.0, 1.052e-3);
  const double nu = water.viscosity / water.density, end = 0.1 * height * height / nu;
  const double peak = force * height * height / (8 * water.viscosity);
  std::printf("cells,steps,dt_s,max_error_of_peak,wall_s\n");
  for (const int cells : {4, 8, 16, 32})
    for (const int steps : {5, 10, 20, 40, 80, 160}) {
      const double h = height / cells;
      pfem::testing::FluidLattice lattice = pfem::testing::driven_channel(cells, h, force);
      pfem::FluidNodes& nodes = lattice.nodes;
      const auto start = std::chrono::steady_clock::now();
      const geometry::AlphaMesh mesh = geometry::alpha_mesh(nodes.position, std::vector<double>(nodes.size(), h), 1.2);
      pfem::FractionalStep step;
      for (int s = 0; s < steps; ++s) step.advance(nodes, mesh, water, Eigen::Vector3d::Zero(), end / steps);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      double error = 0;
      for (std::size_t a = 0; a < nodes.size(); ++a)
        error = std::max(error, std::abs(nodes.velocity[a].x() - series(nodes.position[a].y(), end, height, force, water.viscosity, nu)));
      std::printf("%d,%d,%.6g,%.6g,%.6g\n", cells, steps, end / steps, error / peak, wall);
    }
  return 0;
}
