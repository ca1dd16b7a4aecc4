#pragma once
// Normal and oblique impacts, particle–particle or particle–wall, measured the
// way the closed forms define them: rebound over impact velocity, and the time
// between the overlap's zero crossings (interpolated within a step).

#include "dem_harness.hpp"

namespace millsim::testing {

struct ImpactMeasurement {
  double restitution = 0;    // normal: −(relative normal velocity after)/(before)
  double contact_time = 0;   // s
  double max_overlap = 0;    // m
  Vec3 velocity_after{};     // of particle 0
  Vec3 spin_after{};         // of particle 0
  double most_attractive_force = 0;  // N, most negative normal force while overlapping
};

struct ImpactSetup {
  double radius = 1e-3;        // m
  double density = 3900;       // kg/m³
  double stiffness = 1e5;      // N/m
  MaterialPair pair = frictionless(0);
  double speed = 0.5;          // m/s, of particle 0 (and −speed for particle 1)
  double angle = 0;            // rad from the normal (wall impacts)
  bool against_wall = false;
  double steps_per_contact = 2000;
};

inline double sphere_mass(double radius, double density) { return density * 4.0 / 3.0 * M_PI * radius * radius * radius; }

// Chung & Ooi (2011) test 4: an aluminium oxide sphere (R 2.5 mm, 4000 kg/m³)
// hitting an aluminium alloy plane at 3.9 m/s, θ from the normal, no spin,
// μ = 0.092, e = 0.98. The stiffness reaches the Hertz overlap of the normal
// impact at 3.9 m/s (E* = 65.7 GPa); the sliding-regime results do not
// depend on it.
constexpr double chung_ooi_friction = 0.092, chung_ooi_restitution = 0.98, chung_ooi_radius = 2.5e-3;


inline ImpactSetup chung_ooi_oblique_impact(double theta, double damping_ratio)
{
  ImpactSetup s;
  s.radius = chung_ooi_radius;
  s.density = 4000;
  s.speed = 3.9;
  s.angle = theta;
  s.against_wall = true;
  const double m = sphere_mass(s.radius, s.density);
  const double e_star = 1 / ((1 - 0.23 * 0.23) / 380e9 + (1 - 0.33 * 0.33) / 70e9);
  const double overlap = std::pow(15 * m * 3.9 * 3.9 / (16 * e_star * std::sqrt(s.radius)), 0.4);
  s.stiffness = m * 3.9 * 3.9 / (overlap * overlap);
  s.pair = {damping_ratio, 2.0 / 7.0, 0.0, chung_ooi_friction, 0.0};
  return s;
}

inline ImpactMeasurement measure_impact(const ImpactSetup& s)
{
  const double m = sphere_mass(s.radius, s.density);
  const double m_eff = s.against_wall ? m : 0.5 * m;
  const double zeta = s.pair.normal_damping_ratio;
  const double t_c = M_PI / (std::sqrt(s.stiffness / m_eff) * std::sqrt(1 - zeta * zeta));
  const double dt = t_c / s.steps_per_contact;
  const double gap = 0.5 * s.speed * dt * 20;  // 20 steps of approach before contact

  coupling::InitialParticles p;
  std::vector<AnalyticWall> walls;
  Vec3 normal;  // from the partner to particle 0
  if (s.against_wall) {
    // Wall z = 0, sphere coming down at angle θ from the normal.
    p = spheres({{0, 0, s.radius + gap}}, {{s.speed * std::sin(s.angle), 0, -s.speed * std::cos(s.angle)}}, s.radius, s.density);
    walls.push_back(plane_wall({0, 0, 0}, {0, 0, 1}, s.stiffness));
    normal = {0, 0, 1};
  } else {
    p = spheres({{-s.radius - 0.5 * gap, 0, 0}, {s.radius + 0.5 * gap, 0, 0}}, {{s.speed, 0, 0}, {-s.speed, 0, 0}}, s.radius, s.density);
    normal = {-1, 0, 0};
  }
  DemHarness h(p, s.stiffness, s.pair, walls);
  const auto overlap_now = [&] {
    const auto x = h.positions();
    if (s.against_wall) return s.radius - x[0].z;
    return 2 * s.radius - (x[1].x - x[0].x);
  };
  const auto normal_velocity = [&] {
    const auto v = h.velocities();
    return s.against_wall ? dot(v[0], normal) : dot(v[0] - v[1], normal);
  };
  const double v_before = normal_velocity();
  ImpactMeasurement result;
  double previous = overlap_now(), t = 0, start = -1;
  for (long long k = 0; k < 100 * static_cast<long long>(s.steps_per_contact); ++k) {
    h.step(dt);
    t += dt;
    const double now = overlap_now();
    result.max_overlap = std::max(result.max_overlap, now);
    if (now > 0) {
      const Vec3 f = h.forces_by_id()[0];
      result.most_attractive_force = std::min(result.most_attractive_force, dot(f, normal));
    }
    // Zero crossings, interpolated linearly within the step.
    if (start < 0 && previous <= 0 && now > 0) start = t - dt * now / (now - previous);
    if (start >= 0 && previous > 0 && now <= 0) {
      result.contact_time = (t - dt * (-now) / (previous - now)) - start;
      break;
    }
    previous = now;
  }
  result.restitution = -normal_velocity() / v_before;
  result.velocity_after = h.velocities()[0];
  result.spin_after = h.angular_velocities()[0];
  return result;
}

}  // namespace millsim::testing
