// The contact law in vector lanes (kernels/contact_lanes.cpp), which the pair
// kernel uses on host backends, against linear_contact
// (kernels/laws/linear_contact.hpp), which the law's closed-form tests and the
// device path use. The lanes are the same law written without branches, so
// every branch of linear_contact is visited here: contacts that stick and
// that slide, new springs (zero length), springs turned by small and large
// angles (the series and the exact ratio), tangential damping on and off,
// rolling resistance on and off and at its one-step limit, approaching and
// separating contacts with attractive normal forces. The particle–particle
// verification (tests/verification) then holds the lanes to the closed forms
// through the pair kernel.

#include "kernels/contact_forces.hpp"
#include "kernels/contact_lanes.hpp"
#include "kernels/laws/linear_contact.hpp"
#include "kernels/particle_state.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace millsim {
namespace {

struct Case {
  Vec3 d;        // x_i − x_j, m
  Real r_i, r_j; // m
  Real m_i, m_j, s_i, s_j;
  Vec3 dv, w_i, w_j, spring;
  MaterialPair pair;
};

// Beads of 2–4 mm at 0.1–1% overlap, speeds up to 2 m/s and spins up to 2000
// rad/s (a mill's disc tips), springs up to 1e-4 m in any direction.
Case random_case(std::mt19937_64& rng, int k)
{
  std::uniform_real_distribution<Real> unit(-1, 1), fraction(0, 1);
  const auto vec = [&](Real scale) { return Vec3{scale * unit(rng), scale * unit(rng), scale * unit(rng)}; };
  Case c;
  c.r_i = 1e-3 + 1e-3 * fraction(rng);
  c.r_j = 1e-3 + 1e-3 * fraction(rng);
  Vec3 n = vec(1);
  n = (1 / norm(n)) * n;
  const Real distance = (c.r_i + c.r_j) * (1 - 1e-2 * fraction(rng));
  c.d = distance * n;
  c.m_i = 3900 * 4.18879 * c.r_i * c.r_i * c.r_i;
  c.m_j = 7800 * 4.18879 * c.r_j * c.r_j * c.r_j;
  c.s_i = 4e4 * (0.5 + fraction(rng));
  c.s_j = 4e4 * (0.5 + fraction(rng));
  c.dv = vec(2);
  c.w_i = vec(2000);
  c.w_j = vec(2000);
  // A quarter fresh (no spring), a quarter in the tangent plane (small turn),
  // the rest in any direction (large turns: the exact ratio).
  if (k % 4 == 0) {
    c.spring = Vec3{0, 0, 0};
  } else {
    Vec3 s = vec(1e-4);
    if (k % 4 == 1) s = s - (dot(s, n) * (1 - 1e-3 * fraction(rng))) * n;
    // In single precision, as the list's slots keep it.
    c.spring = Vec3{static_cast<float>(s.x), static_cast<float>(s.y), static_cast<float>(s.z)};
  }
  c.pair.normal_damping_ratio = fraction(rng);
  c.pair.tangential_stiffness_ratio = 2.0 / 7.0;
  c.pair.tangential_damping_ratio = k % 3 == 0 ? 0.0 : fraction(rng);
  // μ from 0 (every contact slides) to 1e3 (none does).
  c.pair.sliding_friction = k % 5 == 0 ? 0.0 : (k % 5 == 1 ? 1e3 : fraction(rng));
  // μ_r = 10: the one-step limit acts where the relative rolling is slow
  // (8 of the 1280 contacts with this seed; the spins here are mostly fast).
  c.pair.rolling_friction = k % 2 == 0 ? 0.0 : (k % 7 == 1 ? 10.0 : 0.02 * fraction(rng));
  return c;
}

// linear_contact evaluated as the pair kernel's inline path evaluates it.
ContactResult inline_law(const Case& c, Real dt, Vec3& spring, Real& overlap, Real& effective_mass)
{
  const Real distance2 = dot(c.d, c.d);
  const Real distance = std::sqrt(distance2);
  ContactGeometry g;
  g.normal = inverse_of_root(distance, distance2) * c.d;
  g.overlap = overlap = c.r_i + c.r_j - distance;
  const Real m_sum = c.m_i + c.m_j, s_sum = c.s_i + c.s_j;
  const Real inverse = 1 / (m_sum * s_sum);
  g.effective_mass = effective_mass = c.m_i * c.m_j * s_sum * inverse;
  g.radius_i = c.r_i;
  g.radius_j = c.r_j;
  g.inertia_i = sphere_inertia(c.m_i, c.r_i);
  g.inertia_j = sphere_inertia(c.m_j, c.r_j);
  const Real k_n = c.s_i * c.s_j * m_sum * inverse;
  const ContactParameters p{k_n, c.pair.normal_damping_ratio, c.pair.tangential_stiffness_ratio * k_n, c.pair.tangential_damping_ratio,
                            c.pair.sliding_friction, c.pair.rolling_friction};
  spring = c.spring;
  return linear_contact(p, g, c.dv, c.w_i, Vec3{0, 0, 0}, c.w_j, dt, spring);
}

void load(ContactLanes& lanes, const Case& c)
{
  const float spring[3] = {static_cast<float>(c.spring.x), static_cast<float>(c.spring.y), static_cast<float>(c.spring.z)};
  lanes.set(lanes.count++, c.d, dot(c.d, c.d), c.r_i, c.r_j, c.m_i, c.m_j, c.s_i, c.s_j, c.dv, c.w_i, c.w_j, spring, c.pair);
}

// |a − b| within 1e-12 of the larger of |b| and `scale`: the two forms round
// differently (the vectorised loop may fuse other multiply–adds than the
// scalar code does), a few units in the last place per operation over a law
// of some 60 operations, 1e-14 relative at most; a wrong branch or term is of
// order 1e-3 and more.
void expect_close(Real a, Real b, Real scale, const char* what, int k)
{
  EXPECT_NEAR(a, b, 1e-12 * std::max(std::fabs(b), scale)) << what << ", case " << k;
}

void expect_close(const Vec3& a, const Vec3& b, Real scale, const char* what, int k)
{
  const Real size = std::max(norm(b), scale);
  EXPECT_NEAR(a.x, b.x, 1e-12 * size) << what << ".x, case " << k;
  EXPECT_NEAR(a.y, b.y, 1e-12 * size) << what << ".y, case " << k;
  EXPECT_NEAR(a.z, b.z, 1e-12 * size) << what << ".z, case " << k;
}

TEST(ContactLanes, GiveTheInlineLawsResultsInEveryBranch)
{
  std::mt19937_64 rng(20261224);
  const Real dt = 2e-6;
  int slid = 0, stuck = 0, rolled = 0, large_turns = 0;
  for (int batch = 0; batch < 40; ++batch) {
    // 29 lanes: a full vector, and a remainder the loop's epilogue takes.
    const int count = batch % 2 == 0 ? ContactLanes::capacity : 29;
    ContactLanes lanes{};
    std::vector<Case> cases;
    for (int k = 0; k < count; ++k) {
      cases.push_back(random_case(rng, batch * ContactLanes::capacity + k));
      load(lanes, cases.back());
    }
    evaluate_contact_lanes(lanes, dt);
    for (int k = 0; k < count; ++k) {
      const Case& c = cases[k];
      Vec3 spring;
      Real overlap, effective_mass;
      const ContactResult r = inline_law(c, dt, spring, overlap, effective_mass);
      const int id = batch * ContactLanes::capacity + k;
      // Scales: the sizes a result of this contact is made of, so that a
      // component that cancels to near zero is held to the contact's size.
      const Real force_scale = norm(r.force) + std::fabs(r.normal_force);
      const Real torque_scale = (c.r_i + c.r_j) * force_scale;
      expect_close(Vec3{lanes.fx[k], lanes.fy[k], lanes.fz[k]}, r.force, force_scale, "force", id);
      expect_close(Vec3{lanes.tix[k], lanes.tiy[k], lanes.tiz[k]}, r.torque_i, torque_scale, "torque on i", id);
      expect_close(Vec3{lanes.tjx[k], lanes.tjy[k], lanes.tjz[k]}, r.torque_j, torque_scale, "torque on j", id);
      expect_close(Vec3{lanes.spring_x[k], lanes.spring_y[k], lanes.spring_z[k]}, spring, norm(spring) + norm(c.spring), "spring", id);
      expect_close(lanes.normal_velocity[k], r.normal_velocity, norm(c.dv) + 2000 * (c.r_i + c.r_j), "v_n", id);
      expect_close(lanes.overlap[k], overlap, 0, "overlap", id);
      expect_close(lanes.effective_mass[k], effective_mass, 0, "m*", id);
      expect_close(lanes.absorbed_power[k], r.absorbed_power, force_scale * (norm(c.dv) + 2000 * (c.r_i + c.r_j)), "absorbed power", id);
      slid += r.sliding ? 1 : 0;
      stuck += r.sliding ? 0 : 1;
      rolled += c.pair.rolling_friction > 0 ? 1 : 0;
      const Real along = dot(c.spring, (1 / norm(c.d)) * c.d);
      large_turns += dot(c.spring, c.spring) > 0 && along * along > 1e-4 * dot(c.spring, c.spring) ? 1 : 0;
    }
  }
  // Every branch was taken, many times.
  EXPECT_GT(slid, 100);
  EXPECT_GT(stuck, 100);
  EXPECT_GT(rolled, 100);
  EXPECT_GT(large_turns, 100);
}

}  // namespace
}  // namespace millsim
