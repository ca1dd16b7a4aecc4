// Taylor–Couette flow (VALIDATION.md §4): fluid between an inner cylinder
// turning at Ω and an outer one at rest, laminar, far below the onset of
// Taylor vortices, on fixed (Eulerian) PFEM nodes. The end effects are
// avoided rather than subtracted: the annulus is closed at the top and the
// bottom by free-slip planes, which carry no torque, so that the flow is
// the infinitely long cylinders' Couette flow. The fluid torque on each
// cylinder comes from the consistent wall reaction (solver/pfem/wall_load).

#include "cross_law.hpp"
#include "solver/pfem/revolved_chamber.hpp"
#include "solver/pfem/wall_load.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace millsim::pfem {
namespace {

const double pi = std::acos(-1.0);
constexpr double inner_radius = 0.02, outer_radius = 0.03;  // R1, R2, m
constexpr int cells = 8;                                    // across the gap
constexpr double spacing = (outer_radius - inner_radius) / cells;
constexpr int layers = 2;  // of nodes spacing apart in z, between the slip planes
constexpr double height = layers * spacing;

struct Couette {
  ChamberFluid nodes;
  std::unique_ptr<FluidDomain> domain;
};

// The annulus as a revolved chamber without discs (solver/pfem/revolved_chamber):
// rings `spacing` apart, the inner cylinder (the shaft) turning at omega
// (rad/s) about +z, the outer (the casing) at rest, every node fixed, `gap_cells`
// spacings across the gap (`height` and `spacing` are those of the default).
// The inner ring's own tetrahedra span the chords of the inner cylinder:
// solid (inside it), dropped.
Couette couette(const Fluid& fluid, double omega, int gap_cells = cells)
{
  const double h = (outer_radius - inner_radius) / gap_cells;
  RevolvedChamber annulus;
  annulus.casing_radius = outer_radius;
  annulus.shaft_radius = inner_radius;
  annulus.height = layers * h;
  annulus.slip_ends = true;
  Couette c{chamber_fluid(annulus, h), {}};
  c.domain = chamber_domain(annulus, c.nodes, fluid, 0);
  c.domain->set_agitator_speed(omega);
  return c;
}

struct Torques {
  double inner = 0, outer = 0;  // N·m about +z, the fluid's on each cylinder
  double time = 0;              // s, until steady
};

// Stepped from rest until the inner torque changes by less than 1e-6 of
// itself over 10 steps of dt: the spin-up decays as e^(−t/τ), so what is
// left then is about 1e-6·τ/(10·dt) of the torque, far below the 2% bound.
Torques steady_torques(Couette& c, double dt)
{
  const Eigen::Vector3d g = Eigen::Vector3d::Zero();
  FluidDomain& d = *c.domain;
  Torques torques;
  double before = 0;
  for (int s = 1; s <= 2000; ++s) {
    d.advance(dt, g);
    torques.time += dt;
    if (s % 10) continue;
    torques.inner = d.agitator_torque(g);
    torques.outer = d.wall_load(c.nodes.casing, Eigen::Vector3d::Zero(), g).torque.z();
    if (std::abs(torques.inner - before) < 1e-6 * std::abs(torques.inner)) return torques;
    before = torques.inner;
  }
  ADD_FAILURE() << "no steady state after 2000 steps";
  return torques;
}

TEST(TaylorCouette, NewtonianTorqueAndProfileFollowTheClosedForm)
{
  // μ = 1 Pa·s, ρ = 1000 kg/m³, Ω = 2 rad/s: Re = Ω·R1·d/ν = 0.4 (Taylor
  // vortices start near 68 for R1/R2 = 0.5, and later for 2/3).
  const double mu = 1.0, omega = 2.0;
  const Fluid fluid = Fluid::newtonian(1000.0, mu);
  Couette c = couette(fluid, omega);
  const Torques t = steady_torques(c, 0.01);
  const double r1 = inner_radius, r2 = outer_radius;
  const double expected = 4 * pi * mu * height * r1 * r1 * r2 * r2 * omega / (r2 * r2 - r1 * r1);
  std::printf("torque on the inner cylinder %.6g N·m (closed form %.6g: %+.3f%%), on the outer %.6g, steady after %.2f s\n",
              -t.inner, expected, 100 * (-t.inner / expected - 1), t.outer, t.time);
  // The 2% (VALIDATION.md §4).
  EXPECT_NEAR(-t.inner, expected, 0.02 * expected);
  // Steady: what the inner cylinder puts in, the outer one takes out (the
  // fluid's angular momentum no longer changes; the free-slip ends carry no
  // torque). Within 1%: the reactions include the momentum terms
  // (wall_load.hpp), so what is left is the angular-momentum defect of the
  // convection's stabilisation, 0.2% of the torque even when spinning up at
  // this viscosity (the spin-up test below), and the steady test's 1e-6.
  EXPECT_NEAR(t.outer, -t.inner, 0.01 * expected);
  // u_θ = A·r + B/r, within 1% of the wall speed Ω·R1 at every node.
  const double a = -omega * r1 * r1 / (r2 * r2 - r1 * r1), b = omega * r1 * r1 * r2 * r2 / (r2 * r2 - r1 * r1);
  double worst = 0;
  const FluidNodes& n = c.domain->nodes();
  for (std::size_t i = 0; i < n.size(); ++i) {
    const Eigen::Vector3d& x = n.position[i];
    const double r = std::hypot(x.x(), x.y());
    const Eigen::Vector3d along(-x.y() / r, x.x() / r, 0);
    worst = std::max(worst, std::abs(n.velocity[i].dot(along) - (a * r + b / r)));
  }
  // 1%: the O(h²) errors of 8 cells across the gap. P1 interpolation of
  // A·r + B/r misses by up to h²/8·|u''| = h²·B/(4·R1³), 0.18% of Ω·R1 at
  // R1, and the rings are polygons whose chords cut the inner cylinder by
  // h²/(8·R1) = 10 μm, 0.13% of Ω·R1 through the wall shear of 5.2 1/s;
  // 1% is a margin of about three over their sum.
  EXPECT_LT(worst, 0.01 * omega * r1);
}

// The Couette flow of a generalised-Newtonian fluid, by 1D quadrature
// (VALIDATION.md §6's construction, in cylinders): the torque T gives the
// shear stress τ(r) = T/(2π·r²·L), each r's shear rate γ̇ solves
// μ(γ̇)·γ̇ = τ, and the inner cylinder's speed is Ω = ∫ γ̇/r dr from R1 to
// R2. T found by bisection on Ω(T) = Ω1. The Cross law's stress rises
// with γ̇ only up to a peak for n > 1 (up to λγ̇ ≈ 2.3 with the slurry's
// n = 1.331): the test stays below it, where γ̇(τ) is one-valued.
// The law is the tests' own (cross_law.hpp), not Fluid's viscosity.
double couette_torque(const millsim::testing::CrossLaw& law, double omega)
{
  const auto rate_at = [&](double tau) { return law.rate_at(tau); };
  auto speed = [&](double torque) {  // Simpson's rule on 2000 intervals
    const int m = 2000;
    const double dr = (outer_radius - inner_radius) / m;
    double sum = 0;
    for (int q = 0; q <= m; ++q) {
      const double r = inner_radius + q * dr;
      const double w = q == 0 || q == m ? 1 : q % 2 ? 4 : 2;
      sum += w * rate_at(torque / (2 * pi * r * r * height)) / r;
    }
    return sum * dr / 3;
  };
  // At most the peak stress at the inner wall, where the stress is largest
  // (a hair below, so that round-off cannot put it past the peak).
  double lo = 0, hi = (1 - 1e-12) * 2 * pi * inner_radius * inner_radius * height * law.stress(law.peak_rate());
  EXPECT_GT(speed(hi), omega) << "the speed needs shear rates beyond the stress peak";
  for (int i = 0; i < 60; ++i) (speed(0.5 * (lo + hi)) < omega ? lo : hi) = 0.5 * (lo + hi);
  return 0.5 * (lo + hi);
}

TEST(TaylorCouette, CrossSlurryTorqueFollowsTheOneDimensionalSolution)
{
  // The slurry (PARAMETERS.md Table 1), Ω = 0.4 rad/s: shear rates up to
  // 2.5 s⁻¹ in the elements next to the inner wall, where the viscosity
  // falls to 0.58 Pa·s (μ0 = 1.498), and the stress is still below its peak
  // (λγ̇ < 2.3; at 0.6 rad/s the 1D solution would need shear rates beyond
  // it). Bound: the 2%.
  const Fluid slurry = Fluid::cross(1480.0, 1.498, 0.006, 0.579, 1.331);
  const double omega = 0.4;
  const double expected = couette_torque(millsim::testing::CrossLaw{1.498, 0.006, 0.579, 1.331}, omega);
  // The same fluid taken as Newtonian at μ0 would need this torque:
  const double r1 = inner_radius, r2 = outer_radius;
  const double newtonian = 4 * pi * slurry.viscosity * height * r1 * r1 * r2 * r2 * omega / (r2 * r2 - r1 * r1);
  ASSERT_LT(expected, 0.7 * newtonian);  // the premise: the thinning matters
  Couette c = couette(slurry, omega);
  const Torques t = steady_torques(c, 0.01);
  const ElementRates rates = element_rates(c.domain->nodes(), c.domain->mesh(), slurry);
  std::printf(
      "torque on the inner cylinder %.6g N·m (1D solution %.6g: %+.3f%%; Newtonian at mu0 %.6g), steady after %.2f s; "
      "shear rates up to %.3g 1/s, viscosities %.3g to %.3g Pa·s\n",
      -t.inner, expected, 100 * (-t.inner / expected - 1), newtonian, t.time,
      *std::max_element(rates.shear_rate.begin(), rates.shear_rate.end()),
      *std::min_element(rates.viscosity.begin(), rates.viscosity.end()),
      *std::max_element(rates.viscosity.begin(), rates.viscosity.end()));
  EXPECT_NEAR(-t.inner, expected, 0.02 * expected);
  EXPECT_NEAR(t.outer, -t.inner, 0.01 * expected);  // as for the Newtonian fluid
}


// The fluid's angular momentum about the axis, Σ_a ρ·M_a·(x_a × u_a)·ẑ with
// M_a the lumped volume of node a (the predictor's mass), kg·m²/s.
double angular_momentum(const FluidDomain& d)
{
  const FluidNodes& n = d.nodes();
  double l = 0;
  for (const auto& t : d.mesh().tetrahedra) {
    const auto x = [&](int k) -> const Eigen::Vector3d& { return n.position[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])]; };
    const double quarter = std::abs((x(1) - x(0)).cross(x(2) - x(0)).dot(x(3) - x(0))) / 24;
    for (int a : t) l += d.fluid().density * quarter * n.position[static_cast<std::size_t>(a)].cross(n.velocity[static_cast<std::size_t>(a)]).z();
  }
  return l;
}

TEST(TaylorCouette, WaterSpinningUpBalancesTheWallTorquesWithItsAngularMomentum)
{
  // Water between the cylinders, 4 cells across the gap, the inner one
  // ramped to Ω = 40 rad/s over 0.1 s and held: cell Reynolds numbers
  // ρ·Ω·R1·h/μ up to 2000, where the convection's stabilisation, not the
  // viscosity, carries the momentum from the wall into the fluid (as for
  // water in the mill). Over the run, the torques the two walls put on the
  // fluid must equal the change of its angular momentum (the free-slip
  // ends carry none): Newton's second law. Bound 6%: the scheme's own
  // angular-momentum defect, since the stabilisation's stress τ·ρ²·c̄⊗r is
  // not symmetric and puts a torque c̄ × r into every element (the same run
  // measured +0.2% at μ = 1 Pa·s, cell Re 0.8; −0.8% at 0.05; −2.6% at
  // 0.01; −4.3% at water's 1e-3). The wall stress alone puts in less than a
  // fifth of the change: the momentum terms are what the reaction needs.
  const Fluid water = Fluid::newtonian(1000.0, 1.0e-3);
  Couette c = couette(water, 0, 4);
  FluidDomain& d = *c.domain;
  const Eigen::Vector3d g = Eigen::Vector3d::Zero();
  const double dt = 5e-4, ramp = 0.1, omega = 40;
  double impulse = 0, stress_impulse = 0;  // N·m·s, of the walls on the fluid
  const double before = angular_momentum(d);
  for (int s = 1; s <= 400; ++s) {
    d.set_agitator_speed(omega * std::min(1.0, s * dt / ramp));
    d.advance(dt, g);
    impulse -= dt * (d.agitator_torque(g) + d.wall_load(c.nodes.casing, Eigen::Vector3d::Zero(), g).torque.z());
    stress_impulse -= dt * (wall_load(d.nodes(), d.mesh(), water, g, c.nodes.agitator, Eigen::Vector3d::Zero()).torque.z() +
                            wall_load(d.nodes(), d.mesh(), water, g, c.nodes.casing, Eigen::Vector3d::Zero()).torque.z());
  }
  const double change = angular_momentum(d) - before;
  std::printf("angular momentum gained %.6g kg·m²/s; walls' angular impulse %.6g (%+.2f%%), of their stress alone %.6g\n", change,
              impulse, 100 * (impulse / change - 1), stress_impulse);
  ASSERT_GT(change, 0);
  EXPECT_NEAR(impulse, change, 0.06 * change);
  // The premise that makes this a test of the momentum terms: without them
  // the reaction would miss most of the change (a fifth: far from the 6%).
  EXPECT_LT(stress_impulse, 0.2 * change);
}

}  // namespace
}  // namespace millsim::pfem
