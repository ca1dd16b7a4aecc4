// Normal restitution and contact time of the linear spring–dashpot against
// the closed forms of Kruggel-Emden et al. (2007), VALIDATION.md §1:
//   t_c = π / (ω0·√(1 − ζ²)),  e = exp(−π·ζ/√(1 − ζ²)),  ω0 = √(k/m*).
// The closed forms hold for a contact that ends when the overlap returns to
// zero with the force allowed to turn attractive, which is what millsim does
// (tested below).

#include "impact.hpp"

#include <gtest/gtest.h>

namespace millsim::testing {
namespace {

struct RestitutionCase {
  double e;
  bool against_wall;
};

class Restitution : public ::testing::TestWithParam<RestitutionCase> {};

TEST_P(Restitution, MatchesTheClosedForm)
{
  const auto [e, wall] = GetParam();
  ImpactSetup s;
  s.against_wall = wall;
  s.pair = frictionless(damping_ratio_for(e));
  const ImpactMeasurement m = measure_impact(s);
  const double m_eff = wall ? sphere_mass(s.radius, s.density) : 0.5 * sphere_mass(s.radius, s.density);
  const double zeta = damping_ratio_for(e);
  const double t_c = M_PI / (std::sqrt(s.stiffness / m_eff) * std::sqrt(1 - zeta * zeta));
  // Tolerances of the issue (0.5% and 1%). At 2000 steps per contact the
  // integrator's own error is O((ω dt)²) ≈ 1e-6 and the half-step velocity in
  // the dashpot shifts e by O(ζ ω dt) ≈ 1e-4, well inside them.
  RecordProperty("restitution_relative_error", std::to_string((m.restitution - e) / e));
  RecordProperty("contact_time_relative_error", std::to_string((m.contact_time - t_c) / t_c));
  EXPECT_NEAR(m.restitution, e, 0.005 * e) << "e = " << e;
  EXPECT_NEAR(m.contact_time, t_c, 0.01 * t_c) << "e = " << e;
}

INSTANTIATE_TEST_SUITE_P(ParticleAndWall, Restitution,
                         ::testing::Values(RestitutionCase{0.1, false}, RestitutionCase{0.2, false}, RestitutionCase{0.5, false},
                                           RestitutionCase{0.8, false}, RestitutionCase{0.9, false}, RestitutionCase{1.0, false},
                                           RestitutionCase{0.1, true}, RestitutionCase{0.2, true}, RestitutionCase{0.5, true},
                                           RestitutionCase{0.8, true}, RestitutionCase{0.9, true}, RestitutionCase{1.0, true}),
                         [](const auto& info) {
                           return std::string(info.param.against_wall ? "Wall" : "Particle") + "_e" +
                                  std::to_string(static_cast<int>(std::lround(100 * info.param.e)));
                         });

TEST(ContactLaw, ContactEndsAtZeroOverlapWithAnAttractiveForceBeforeIt)
{
  // Strong damping (e = 0.2): in the last part of the contact the dashpot
  // outweighs the spring, so the force pulls the spheres together while they
  // still overlap, and stops only when the overlap reaches zero.
  ImpactSetup s;
  s.pair = frictionless(damping_ratio_for(0.2));
  const ImpactMeasurement m = measure_impact(s);
  EXPECT_LT(m.most_attractive_force, 0.0);
  // Clipping the force at zero would end the contact early and give a higher
  // e than the closed form, which holds here to 0.5%.
  EXPECT_NEAR(m.restitution, 0.2, 0.001);
}

TEST(ContactLaw, MaximumOverlapOfAnElasticImpactIsVTimesSqrtMassOverStiffness)
{
  ImpactSetup s;  // e = 1
  const ImpactMeasurement m = measure_impact(s);
  const double m_eff = 0.5 * sphere_mass(s.radius, s.density);
  // Relative speed 2v; δ_max = 2v·√(m*/k) for the undamped linear spring.
  const double expected = 2 * s.speed * std::sqrt(m_eff / s.stiffness);
  EXPECT_NEAR(m.max_overlap, expected, 1e-3 * expected);  // sampled at 2000 steps per contact: < 1e-5 low
}

TEST(ContactLaw, CylinderWallGivesThePlaneWallRestitution)
{
  // A bead inside a cylinder (R = 0.1 m, axis z) moving radially outwards
  // hits the casing as it would a plane: same m* = m, same closed form.
  const double e = 0.5, radius = 1e-3, density = 3900, k = 1e5, speed = 0.5;
  const double m = sphere_mass(radius, density);
  const double zeta = damping_ratio_for(e);
  const double t_c = M_PI / (std::sqrt(k / m) * std::sqrt(1 - zeta * zeta));
  const double dt = t_c / 2000;
  AnalyticWall casing{};
  casing.shape = WallShape::cylinder;
  casing.point = {0, 0, 0};
  casing.direction = {0, 0, 1};
  casing.radius = 0.1;
  casing.media_inside = 1;
  casing.stiffness_constant = 2 * k;
  const double start = 0.1 - radius - 20 * speed * dt;
  DemHarness h(spheres({{start, 0, 0.05}}, {{speed, 0, 0}}, radius, density), k, frictionless(zeta), {casing});
  for (int s = 0; s < 100000 && h.positions()[0].x >= start - 1e-9; ++s) h.step(dt);
  EXPECT_NEAR(-h.velocities()[0].x / speed, e, 0.005 * e);  // the 0.5%
}

TEST(ContactLaw, CollisionEnergyLandsInItsSpectrumBin)
{
  // Head-on at ±0.5 m/s: E_n = ½·m*·(1 m/s)² at impact, one collision counted
  // once (not once per side of the pair).
  ImpactSetup s;
  const double m_eff = 0.5 * sphere_mass(s.radius, s.density);
  const double energy = 0.5 * m_eff * (2 * s.speed) * (2 * s.speed);
  const double e_n = std::log10(energy);
  const int bin = static_cast<int>(std::floor((e_n + 15) * 10));
  auto p = spheres({{-s.radius - 1e-6, 0, 0}, {s.radius + 1e-6, 0, 0}}, {{s.speed, 0, 0}, {-s.speed, 0, 0}}, s.radius, s.density);
  DemHarness h(p, s.stiffness, frictionless(0), {});
  const double dt = M_PI * std::sqrt(m_eff / s.stiffness) / 2000;
  for (int k = 0; k < 6000; ++k) h.step(dt);
  const auto counts = h.collision_counts();
  long long total = 0;
  for (long long c : counts) total += c;
  EXPECT_EQ(total, 1);
  EXPECT_EQ(counts[bin], 1) << "E = " << energy << " J";
}

}  // namespace
}  // namespace millsim::testing
