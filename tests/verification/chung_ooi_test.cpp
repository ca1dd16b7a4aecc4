// Chung & Ooi (2011) impact benchmarks 1–4 (VALIDATION.md §2), adapted to the
// linear law: the normal stiffness of each case is chosen so that the linear
// spring reaches the Hertz maximum overlap of the table at the test's impact
// speed, k = m*·v²/δ_max². Compared: restitution (tests 1–3), maximum
// overlap (tests 1–3), and in test 4 the tangential restitution, rebound spin
// and rebound angle in the gross-sliding regime (θ ≥ 32.5°), where they follow
// from rigid-body impulse theory whatever the contact stiffness. Not compared:
// force–time curves and contact times (a linear spring has t_c = π√(m*/k),
// Hertz 2.94·δ_max/v: the two differ by design), which are reported; the
// linear contact time is checked against its own closed form (tests 1–3).

#include "impact.hpp"

#include <gtest/gtest.h>

namespace millsim::testing {
namespace {

struct NormalCase {
  const char* name;
  double radius, density, speed;  // m, kg/m³, m/s (each sphere's, or the sphere's against the wall)
  bool against_wall;
  double hertz_overlap;  // m, VALIDATION.md §2 table
  double hertz_time;     // s
};

class ChungOoiNormal : public ::testing::TestWithParam<NormalCase> {};

TEST_P(ChungOoiNormal, ElasticImpactReboundsAtImpactSpeedWithTheHertzOverlap)
{
  const NormalCase c = GetParam();
  ImpactSetup s;
  s.radius = c.radius;
  s.density = c.density;
  s.speed = c.speed;
  s.against_wall = c.against_wall;
  const double m = sphere_mass(c.radius, c.density), m_eff = c.against_wall ? m : 0.5 * m;
  const double v_rel = c.against_wall ? c.speed : 2 * c.speed;
  s.stiffness = m_eff * v_rel * v_rel / (c.hertz_overlap * c.hertz_overlap);
  const ImpactMeasurement r = measure_impact(s);
  EXPECT_NEAR(r.restitution, 1.0, 1e-4);  // no damping: energy back to round-off and O((ω dt)²)
  EXPECT_NEAR(r.max_overlap, c.hertz_overlap, 1e-3 * c.hertz_overlap);  // peak sampled at 2000 steps per contact
  const double linear_time = M_PI * std::sqrt(m_eff / s.stiffness);
  // 1%: the tolerance for the contact time (measured between the
  // interpolated zero crossings of the overlap, 2000 steps per contact).
  EXPECT_NEAR(r.contact_time, linear_time, 0.01 * linear_time);
  RecordProperty("linear_contact_time_us", std::to_string(r.contact_time * 1e6));
  RecordProperty("hertz_contact_time_us", std::to_string(c.hertz_time * 1e6));
}

INSTANTIATE_TEST_SUITE_P(Tests1To3, ChungOoiNormal,
                         ::testing::Values(NormalCase{"Test1Glass", 0.01, 2800, 10, false, 274.1e-6, 40.34e-6},
                                           NormalCase{"Test1Limestone", 0.01, 2500, 10, false, 368.3e-6, 54.20e-6},
                                           NormalCase{"Test2AluminiumAlloy", 0.1, 2699, 0.2, true, 49.72e-6, 731.7e-6},
                                           NormalCase{"Test2MagnesiumAlloy", 0.1, 1800, 0.2, true, 52.12e-6, 767.1e-6},
                                           NormalCase{"Test3AluminiumOxide", 2.5e-3, 4000, 3.9, true, 8.089e-6, 6.105e-6},
                                           NormalCase{"Test3CastIron", 2.5e-3, 7000, 3.9, true, 17.19e-6, 12.97e-6}),
                         [](const auto& info) { return std::string(info.param.name); });

class ChungOoiRestitutionSweep : public ::testing::TestWithParam<double> {};

TEST_P(ChungOoiRestitutionSweep, ReboundOverImpactSpeedIsThePrescribedRestitution)
{
  // Test 3, aluminium oxide sphere on a rigid plane at 3.9 m/s.
  const double e = GetParam();
  ImpactSetup s;
  s.radius = 2.5e-3;
  s.density = 4000;
  s.speed = 3.9;
  s.against_wall = true;
  s.stiffness = sphere_mass(s.radius, s.density) * s.speed * s.speed / (8.089e-6 * 8.089e-6);
  s.pair = frictionless(damping_ratio_for(e));
  const ImpactMeasurement r = measure_impact(s);
  RecordProperty("restitution", std::to_string(r.restitution));
  EXPECT_NEAR(r.restitution, e, 0.005 * e);  // the 0.5%
}

INSTANTIATE_TEST_SUITE_P(Test3, ChungOoiRestitutionSweep, ::testing::Values(0.1, 0.3, 0.5, 0.7, 0.9, 1.0),
                         [](const auto& info) { return "e" + std::to_string(static_cast<int>(std::lround(100 * info.param))); });

class ChungOoiOblique : public ::testing::TestWithParam<double> {};

TEST_P(ChungOoiOblique, GrossSlidingFollowsRigidBodyImpulseTheory)
{
  const double theta = GetParam() * M_PI / 180, mu = chung_ooi_friction, e = chung_ooi_restitution, R = chung_ooi_radius;
  const ImpactSetup s = chung_ooi_oblique_impact(theta, damping_ratio_for(e));
  const ImpactMeasurement r = measure_impact(s);
  const double v_n = 3.9 * std::cos(theta), v_t = 3.9 * std::sin(theta);
  const double e_t = 1 - mu * (1 + e) / std::tan(theta);
  const double spin = 2.5 * mu * (1 + e) * v_n / R;
  const double angle = std::atan((e_t * v_t - spin * R) / (e * v_n)) * 180 / M_PI;
  // The 2%: impulse theory is exact for a contact that slides from
  // start to end; the measured e (0.98 to 0.5%) enters through (1 + e).
  const double measured_angle = std::atan((r.velocity_after.x - r.spin_after.y * R) / r.velocity_after.z) * 180 / M_PI;
  RecordProperty("tangential_restitution", std::to_string(r.velocity_after.x / v_t) + " (theory " + std::to_string(e_t) + ")");
  RecordProperty("rebound_spin", std::to_string(r.spin_after.y) + " (theory " + std::to_string(spin) + ")");
  RecordProperty("rebound_angle_deg", std::to_string(measured_angle) + " (theory " + std::to_string(angle) + ")");
  EXPECT_NEAR(r.velocity_after.x / v_t, e_t, 0.02 * e_t) << "tangential restitution";
  EXPECT_NEAR(r.spin_after.y, spin, 0.02 * spin) << "rebound spin";
  EXPECT_NEAR(measured_angle, angle, 0.02 * std::abs(angle)) << "rebound angle at the contact point";
}

INSTANTIATE_TEST_SUITE_P(Test4SlidingRegime, ChungOoiOblique, ::testing::Values(40.0, 50.0, 60.0, 70.0, 80.0),
                         [](const auto& info) { return "theta" + std::to_string(static_cast<int>(info.param)); });

}  // namespace
}  // namespace millsim::testing
