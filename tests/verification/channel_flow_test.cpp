// Channel flows on a fixed (Eulerian) lattice of PFEM nodes, the issue's
// Poiseuille, inflow/outflow and Cross-fluid checks (VALIDATION.md §6):
// plates at y = 0 and y = H (no slip), free-slip planes at z = 0 and z = W,
// so the flow is plane.

#include "cross_law.hpp"
#include "fluid_lattice.hpp"

#include "geometry/alpha_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

namespace millsim::pfem {
namespace {

using millsim::testing::CrossLaw;

using testing::driven_channel;
using testing::FluidLattice;
using testing::plane_channel;

std::vector<char> section(const FluidLattice& lattice, int i)
{
  std::vector<char> flags(lattice.nodes.size(), 0);
  for (std::size_t a = 0; a < flags.size(); ++a) flags[a] = lattice.at(a).i == i;
  return flags;
}

// The plane channel 40 cells long and 10 across, with a plug of `plug` m/s
// held at x = 0 (its wall nodes at rest) and the end x = 40·h open.
FluidLattice plug_inflow_channel(double h, double plug)
{
  FluidLattice lattice = plane_channel(40, 10, h);
  FluidNodes& nodes = lattice.nodes;
  for (std::size_t a = 0; a < nodes.size(); ++a) {
    const auto at = lattice.at(a);
    if (at.i == 0) {
      nodes.wall_velocity[a] = nodes.wall[a] ? Eigen::Vector3d::Zero() : Eigen::Vector3d(plug, 0, 0);
      nodes.wall[a] = 1;
    }
    nodes.outflow[a] = at.i == 40;
  }
  return lattice;
}

// Steps of duration/200 (the implicit viscosity needs no smaller step for
// these steady flows), or the stable step of the current state where that is
// smaller (the limits of state n choose step n + 1), until `duration`;
// returns the number of steps.
int run_for(FractionalStep& step, FluidNodes& nodes, const geometry::AlphaMesh& mesh, const Fluid& fluid, double duration)
{
  const double largest = duration / 200;
  double time = 0, dt = std::min(largest, step.limits(nodes, mesh, fluid).stable_step());
  int steps = 0;
  while (time < duration) {
    dt = std::min(dt, duration - time);
    const FluidStepReport report = step.advance(nodes, mesh, fluid, Eigen::Vector3d::Zero(), dt);
    time += dt;
    ++steps;
    dt = std::min(largest, report.stable_step());
  }
  return steps;
}

TEST(ChannelFlow, PoiseuilleBetweenPlatesMatchesTheClosedForm)
{
  // Water (PARAMETERS.md) between plates H = 1 cm apart, 10 cells across,
  // driven by G = 0.1 N/m³ (a pressure gradient of 0.1 Pa/m):
  // u(y) = G·y·(H − y)/(2μ), peak 1.19 mm/s, Re = ρ·ū·H/μ = 7.5.
  const double height = 0.01, h = height / 10, force = 0.1;
  const Fluid water = Fluid::newtonian(1000.0, 1.052e-3);
  FluidLattice lattice = driven_channel(10, h, force);
  FluidNodes& nodes = lattice.nodes;
  const geometry::AlphaMesh mesh = geometry::alpha_mesh(nodes.position, std::vector<double>(nodes.size(), h), 1.2);
  FractionalStep step;
  // The slowest transient, the first cross-channel mode, decays as
  // exp(−π²·ν·t/H²): after 0.8·H²/ν it is e^−7.9 = 4e-4 of the start.
  const int steps = run_for(step, nodes, mesh, water, 0.8 * height * height * water.density / water.viscosity);
  const double peak = force * height * height / (8 * water.viscosity);
  double worst = 0;
  for (std::size_t a = 0; a < nodes.size(); ++a) {
    const double y = nodes.position[a].y();
    worst = std::max(worst, (nodes.velocity[a] - Eigen::Vector3d(force * y * (height - y) / (2 * water.viscosity), 0, 0)).norm());
  }
  std::printf("%d steps; largest |u − u_Poiseuille| = %.3g%% of the peak %.4g m/s\n", steps, 100 * worst / peak, peak);
  EXPECT_LT(worst, 0.01 * peak);  // the 1% on the profile
}

TEST(ChannelFlow, PlugInflowDevelopsPoiseuilleAndTheOutletDeliversTheInflow)
{
  // Water (PARAMETERS.md), H = 1 cm, 10 cells across, 4·H long; plug inflow
  // of U = 0.1 mm/s at x = 0 (Re = ρ·U·H/μ = 0.95), outflow at x = 4·H.
  const double height = 0.01, h = height / 10, plug = 1e-4;
  const Fluid water = Fluid::newtonian(1000.0, 1.052e-3);
  FluidLattice lattice = plug_inflow_channel(h, plug);
  FluidNodes& nodes = lattice.nodes;
  const geometry::AlphaMesh mesh = geometry::alpha_mesh(nodes.position, std::vector<double>(nodes.size(), h), 1.2);
  FractionalStep step;
  // The slowest transient, the first cross-channel mode, decays as
  // exp(−π²·ν·t/H²): after 0.8·H²/ν it is e^−7.9 = 4e-4 of the start.
  const int steps = run_for(step, nodes, mesh, water, 0.8 * height * height * water.density / water.viscosity);

  // Inflow through the inlet section: P1 between the wall nodes (u = 0) and
  // the plug: Q = U·(H − h)·W.
  const double width = 2 * h, inflow = plug * (height - h) * width;
  const double inlet = -boundary_flow_rate(nodes, mesh, section(lattice, 0));
  const double outlet = boundary_flow_rate(nodes, mesh, section(lattice, 40));
  std::printf("%d steps; inflow %.6g m³/s (P1 plug %.6g), outflow %.6g m³/s (%.2g relative)\n", steps, inlet, inflow, outlet, outlet / inflow - 1);
  EXPECT_NEAR(inlet, inflow, 1e-12 * inflow);  // the prescribed velocities, integrated exactly
  // The 1%: the steady outlet delivers the inflow.
  EXPECT_NEAR(outlet, inflow, 0.01 * inflow);

  // Developed plane Poiseuille flow, u(y) = 6·Ū·(y/H)(1 − y/H), at two
  // cross-sections downstream of the entrance length (about 0.6·H at this
  // Re). Its flow rate is measured as the discrete one is, P1 between the
  // nodes (the trapezoidal rule, which gives ∫y(1 − y) = (1 − 1/N²)/6 with N
  // cells), so Ū = Q/(H·W·(1 − 1/N²)); the exact integral would put the
  // reference 1/N² = 1% lower, an O(h²) error of the P1 flux, not of the
  // profile.
  const double mean = inflow / (height * width * (1 - 1.0 / 100)), peak = 1.5 * mean;
  for (int i : {20, 30}) {
    double worst = 0;
    for (std::size_t a = 0; a < nodes.size(); ++a) {
      if (lattice.at(a).i != i) continue;
      const double y = nodes.position[a].y() / height;
      worst = std::max(worst, std::abs(nodes.velocity[a].x() - 6 * mean * y * (1 - y)));
      // Plane flow: the slip planes hold u_z = 0; the middle layer's u_z,
      // from the lattice's tetrahedra not being symmetric in z, stays small.
      // Against 0 (the plane flow has none): 1e-3 of the peak, a tenth of the
      // profile's 1% bound, is a margin over the measured u_z, not an
      // estimate of it.
      EXPECT_NEAR(nodes.velocity[a].z(), 0.0, 1e-3 * peak);
    }
    std::printf("x = %.1f·H: largest |u − u_Poiseuille| = %.3g%% of the peak\n", i * h / height, 100 * worst / peak);
    EXPECT_LT(worst, 0.01 * peak);  // the 1% on the profile
  }
}

TEST(ChannelFlow, ConvectionDominatedInflowIsStableBeyondTheGalerkinLimit)
{
  // The plug inflow at Re = ρ·U·H/μ = 200 (U = 21 mm/s, cell Péclet 20):
  // unstabilised Galerkin convection with forward Euler needs Δt ≤ 2ν/|c|²
  // (about 2 ms at 1.5·U); with the orthogonal sub-scales of the convective
  // term the limit is about h/|c|, and the flow must settle, without
  // wiggles, to an outlet that delivers the inflow.
  const double height = 0.01, h = height / 10, plug = 0.021;
  const Fluid water = Fluid::newtonian(1000.0, 1.052e-3);
  FluidLattice lattice = plug_inflow_channel(h, plug);
  FluidNodes& nodes = lattice.nodes;
  const geometry::AlphaMesh mesh = geometry::alpha_mesh(nodes.position, std::vector<double>(nodes.size(), h), 1.2);
  FractionalStep step;
  // Five flow-through times, 4·H/U each, at half the stable step (and at
  // most duration/100: at rest the state has no limit).
  const double duration = 5 * 4 * height / plug, cap = duration / 100;
  double time = 0, smallest = 1, largest = 0;
  int steps = 0;
  double dt = std::min(cap, 0.5 * step.limits(nodes, mesh, water).stable_step());
  while (time < duration) {
    const FluidStepReport report = step.advance(nodes, mesh, water, Eigen::Vector3d::Zero(), dt);
    time += dt;
    ++steps;
    smallest = std::min(smallest, dt);
    largest = std::max(largest, report.max_speed);
    dt = std::min(cap, 0.5 * report.stable_step());
  }
  const double galerkin = 2 * water.viscosity / water.density / (largest * largest);
  const double inflow = plug * (height - h) * 2 * h;  // P1 between the wall nodes and the plug, as above
  const double outlet = boundary_flow_rate(nodes, mesh, section(lattice, 40));
  std::printf("%d steps, the smallest %.3g s (Galerkin's 2ν/|c|² %.3g s); outflow %.6g m³/s, inflow %.6g (%.2g relative); top speed %.3g m/s\n",
              steps, smallest, galerkin, outlet, inflow, outlet / inflow - 1, largest);
  // The step the stabilised scheme ran on, at half its limit, is several
  // times what the unstabilised one would allow: half of h/|c| over 2ν/|c|²
  // is h·|c|/(4ν) = 7.5 at |c| = 1.5·U (measured 7.7, docs/pfem.md); 3 asks
  // for well beyond Galerkin's step without depending on the limit's constant.
  EXPECT_GT(smallest, 3 * galerkin);
  EXPECT_NEAR(outlet, inflow, 0.01 * inflow);  // the 1% at steady state
  // No wiggles: the developing profile stays between rest and 1.6·U (the
  // developed parabola's peak is 1.5·U), and the flow stays plane. The
  // entering flow has u_x ≥ 0 (no backflow in a straight channel): −0.01·U
  // (1% of U, as for the outflow) is a margin over the measured undershoot,
  // far inside the unstabilised scheme's wiggles, which reach 3·U
  // (docs/pfem.md).
  for (std::size_t a = 0; a < nodes.size(); ++a) {
    EXPECT_GT(nodes.velocity[a].x(), -0.01 * plug) << a;
    EXPECT_LT(nodes.velocity[a].x(), 1.6 * plug) << a;
  }
}

// u(s) = ∫_s^b γ̇(τ(σ)) dσ, Simpson's rule on 400 intervals.
double velocity_from_wall(const std::function<double(double)>& rate, double s, double b)
{
  const int m = 400;
  const double d = (b - s) / m;
  double sum = rate(s) + rate(b);
  for (int q = 1; q < m; ++q) sum += (q % 2 ? 4 : 2) * rate(s + q * d);
  return sum * d / 3;
}

TEST(ChannelFlow, CrossViscosityHasItsLimitsAndHalfwayPoint)
{
  // Eq. 13 with the slurry's numbers: μ0 at rest, μ∞ + (μ0 − μ∞)/2 at
  // λ·γ̇ = 1 whatever n, and μ∞ approached at high shear ((λγ̇)^n = 1e8:
  // 1.5e-8 Pa·s above μ∞).
  const Fluid slurry = Fluid::cross(1480.0, 1.498, 0.006, 0.579, 1.331);
  EXPECT_DOUBLE_EQ(slurry.viscosity_at(0.0), 1.498);
  EXPECT_DOUBLE_EQ(slurry.viscosity_at(1 / 0.579), 0.006 + (1.498 - 0.006) / 2);
  EXPECT_NEAR(slurry.viscosity_at(std::pow(1e8, 1 / 1.331) / 0.579), 0.006, 2e-8);
  EXPECT_DOUBLE_EQ(Fluid::newtonian(1000.0, 1.052e-3).viscosity_at(1e6), 1.052e-3);
}

TEST(ChannelFlow, SemiAnalyticReferenceMatchesTheClosedFormCrossPipe)
{
  // VALIDATION.md §6: Cross fluid, exponent 1, μ∞ = 0, μ0 = 1, λ = 0.5,
  // G = 2, R = 1 in a pipe (τ = G·r/2): u(0) = 0.772589, u(0.5) = 0.621860.
  const CrossLaw law{1.0, 0.0, 0.5, 1.0};
  const auto rate = [&](double r) { return law.rate_at(2.0 * r / 2); };
  // Table values given to 6 digits.
  EXPECT_NEAR(velocity_from_wall(rate, 0.0, 1.0), 0.772589, 1e-6);
  EXPECT_NEAR(velocity_from_wall(rate, 0.5, 1.0), 0.621860, 1e-6);
}

TEST(ChannelFlow, CrossSlurryBetweenPlatesMatchesTheSemiAnalyticProfileAndFlowRate)
{
  // The slurry of PARAMETERS.md (ρ 1480, μ0 1.498 Pa·s, μ∞ 0.006 Pa·s,
  // λ 0.579 s, n 1.331) between plates 1 cm apart, driven by a volume force
  // G = 240 N/m³ along x (τ = G·s from the midplane, wall stress 1.2 Pa:
  // the wall shear rate is 1.4 1/s, where μ = 0.86 Pa·s against 1.498 at
  // the midplane). Both ends are open (p = 0, do-nothing), so the developed
  // flow is the steady state everywhere: a 2-cell length suffices.
  const double height = 0.01, h = height / 20, force = 240.0;
  const Fluid slurry = Fluid::cross(1480.0, 1.498, 0.006, 0.579, 1.331);
  const CrossLaw law{1.498, 0.006, 0.579, 1.331};
  FluidLattice lattice = driven_channel(20, h, force);
  FluidNodes& nodes = lattice.nodes;
  const geometry::AlphaMesh mesh = geometry::alpha_mesh(nodes.position, std::vector<double>(nodes.size(), h), 1.2);
  FractionalStep step;
  // The lowest cross-channel mode decays at least as fast as with the
  // wall's (smallest) viscosity, the shear-thinned one: e^−7.9 after
  // 0.8·H²·ρ/μ_wall, the slowest decay the channel can have.
  const double b = height / 2, wall_rate = law.rate_at(force * b);
  const int steps = run_for(step, nodes, mesh, slurry, 0.8 * height * height * slurry.density / slurry.viscosity_at(wall_rate));

  const auto rate = [&](double s) { return law.rate_at(force * s); };
  double worst = 0, peak = velocity_from_wall(rate, 0.0, b);
  for (std::size_t a = 0; a < nodes.size(); ++a) {
    if (lattice.at(a).i != 1) continue;
    const double s = std::abs(nodes.position[a].y() - b);
    worst = std::max(worst, std::abs(nodes.velocity[a].x() - velocity_from_wall(rate, s, b)));
  }
  // Flow rate per unit width: 2·∫_0^b u(s) ds (Simpson on 200 intervals of
  // the semi-analytic u).
  double reference = 0;
  {
    const int m = 200;
    const double d = b / m;
    for (int q = 0; q <= m; ++q) reference += (q == 0 || q == m ? 1 : q % 2 ? 4 : 2) * velocity_from_wall(rate, q * d, b);
    reference *= 2 * d / 3;
  }
  const double width = 2 * h, rate_per_width = boundary_flow_rate(nodes, mesh, section(lattice, 2)) / width;
  std::printf("%d steps; peak %.5g m/s, largest |u − u_ref| = %.3g%% of the peak; flow rate %.6g against %.6g m²/s (%.3g%%)\n", steps, peak,
              100 * worst / peak, rate_per_width, reference, 100 * (rate_per_width / reference - 1));
  EXPECT_LT(worst, 0.02 * peak);                          // the 2% on the profile
  EXPECT_NEAR(rate_per_width, reference, 0.02 * reference);  // and on the flow rate
}

}  // namespace
}  // namespace millsim::pfem
