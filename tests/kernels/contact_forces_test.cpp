// The bead–bead kernel (kernels/contact_forces.cpp) against brute force: every
// pair of beads is tried, and each touching one gets linear_contact
// (kernels/laws/linear_contact.hpp, held to the closed forms by
// tests/verification) with the kernel's geometry, masses and series
// stiffness. What the kernel adds to each bead (force and torque), what it
// keeps for each pair (spring and touching flag), the impacts it counts and
// the contacts it reports must be the brute force's, over two steps: the
// first with every contact fresh, the second after every bead has moved by
// up to 40 µm (no rebuild: half the skin is 150 µm), so that contacts go on
// with their springs, end (spring and flag cleared) and begin (impacts).
//
// The beads overlap by far more than a bed's: 3000 of them, 0.5–1.5 mm in a
// 2 cm box, about 7 touching pairs a bead. That puts thousands of touching
// pairs into each unit of the host sweep (a z layer of cells), far more
// than one batch of lanes (ContactLanes) holds, so every hand-over of a
// batch is visited many times. A second case gives four beads a radius of
// 3 mm, so that one bead lists more pairs than a batch holds.

#include "kernels/contact_forces.hpp"
#include "kernels/contact_lanes.hpp"
#include "kernels/contact_search.hpp"
#include "kernels/contact_sums.hpp"
#include "kernels/laws/linear_contact.hpp"
#include "solver/coupling/particle_transfer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

namespace millsim {
namespace {

using contact_detail::law_parameters;

// Two materials, so that each of the three material pairs (with its own
// damping, friction and rolling resistance) is looked up.
const std::vector<SolidMaterial> solids = {SolidMaterial{2500, 0, 5e4}, SolidMaterial{7800, 2e7, 0}};
const MaterialPair table[2][2] = {{{0.5, 0.4, 0.0, 0.3, 0.0}, {0.3, 2.0 / 7, 0.2, 0.5, 0.01}},
                                  {{0.3, 2.0 / 7, 0.2, 0.5, 0.01}, {0.1, 0.6, 0.5, 0.1, 0.05}}};

// A pair's spring and touching flag, kept under (owner, partner) in the
// particle order of the list.
struct History {
  Vec3 spring{0, 0, 0};
  bool touching = false;
};

struct Expected {
  std::vector<Vec3> force, torque;                // per bead, N and N·m
  std::vector<Vec3> force_scale, torque_scale;    // per bead: the sums of the contributions' magnitudes
  long long touching = 0;
  long long fresh = 0;    // contacts begun this step
  long long impacts = 0;  // those of them at or above the spectrum's lowest energy
};

// One step of brute force over the beads in the order of `state`, updating
// `history`; impacts counted from `lowest_energy` (J) up.
Expected brute_force(const ParticleState& state, Real dt, Real lowest_energy, std::map<std::pair<int, int>, History>& history)
{
  const auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.position);
  const auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.velocity);
  const auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.angular_velocity);
  const auto material = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.material);
  const int n = static_cast<int>(state.size());
  const auto row3 = [](const auto& view, int i) { return Vec3{view(i, 0), view(i, 1), view(i, 2)}; };
  const auto magnitude = [](const Vec3& a) { return Vec3{std::abs(a.x), std::abs(a.y), std::abs(a.z)}; };
  Expected e;
  e.force.assign(n, Vec3{0, 0, 0});
  e.torque = e.force_scale = e.torque_scale = e.force;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Vec3 d = row3(x, i) - row3(x, j);
      const Real r_i = x(i, 3), r_j = x(j, 3), distance = norm(d);
      auto found = history.find({i, j});
      if (!(distance < r_i + r_j)) {
        if (found != history.end()) history.erase(found);
        continue;
      }
      History& h = history[{i, j}];
      const SolidMaterial &a = solids[material(i)], &b = solids[material(j)];
      const Real m_i = a.mass(r_i), m_j = b.mass(r_j), s_i = a.stiffness_factor(r_i), s_j = b.stiffness_factor(r_j);
      ContactGeometry g;
      g.normal = (1 / distance) * d;
      g.overlap = r_i + r_j - distance;
      g.effective_mass = m_i * m_j / (m_i + m_j);
      g.radius_i = r_i;
      g.radius_j = r_j;
      g.inertia_i = sphere_inertia(m_i, r_i);
      g.inertia_j = sphere_inertia(m_j, r_j);
      const ContactResult r = linear_contact(law_parameters(table[material(i)][material(j)], s_i * s_j / (s_i + s_j)), g, row3(v, i),
                                             row3(w, i), row3(v, j), row3(w, j), dt, h.spring);
      // The kernel keeps springs in single precision.
      h.spring = Vec3{static_cast<float>(h.spring.x), static_cast<float>(h.spring.y), static_cast<float>(h.spring.z)};
      if (!h.touching) {
        ++e.fresh;
        if (0.5 * g.effective_mass * r.normal_velocity * r.normal_velocity >= lowest_energy) ++e.impacts;
      }
      h.touching = true;
      ++e.touching;
      e.force[i] = e.force[i] + r.force;
      e.force[j] = e.force[j] - r.force;
      e.torque[i] = e.torque[i] + r.torque_i;
      e.torque[j] = e.torque[j] + r.torque_j;
      e.force_scale[i] = e.force_scale[i] + magnitude(r.force);
      e.force_scale[j] = e.force_scale[j] + magnitude(r.force);
      e.torque_scale[i] = e.torque_scale[i] + magnitude(r.torque_i);
      e.torque_scale[j] = e.torque_scale[j] + magnitude(r.torque_j);
    }
  return e;
}

Real component(const Vec3& a, int d) { return d == 0 ? a.x : d == 1 ? a.y : a.z; }

long long counted_impacts(const CollisionSpectrum& spectrum)
{
  const auto counts = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), spectrum.counts);
  long long total = 0;
  for (std::size_t b = 0; b < counts.extent(0); ++b) total += counts(b);
  return total;
}

// The kernel's sums and each pair's history against the brute force's. The
// brute force then takes the kernel's springs as its own, so that the next
// step starts both from the same history.
void expect_same(const ParticleState& state, const NeighborList& list, const ContactSummary& summary, const Expected& e,
                 std::map<std::pair<int, int>, History>& history, int step)
{
  const auto force = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.force);
  const auto torque = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.torque);
  const int n = static_cast<int>(state.size());
  // The kernel forms the normal as d·|d|/d², sums in its own order and
  // evaluates the law in lanes (within 1e-12 of linear_contact's results,
  // tests/kernels/contact_lanes_test.cpp): round-off of a few dozen terms of
  // the bead's sum, far below 1e-10 of their magnitudes.
  const Real tolerance = 1e-10;
  int wrong = 0;
  for (int i = 0; i < n && wrong < 10; ++i)
    for (int d = 0; d < 3; ++d) {
      const Real f = component(e.force[i], d), t = component(e.torque[i], d);
      if (std::abs(force(i, d) - f) > tolerance * component(e.force_scale[i], d) ||
          std::abs(torque(i, d) - t) > tolerance * component(e.torque_scale[i], d)) {
        ADD_FAILURE() << "step " << step << ", bead " << i << ", component " << d << ": force " << force(i, d) << " N, expected " << f
                      << "; torque " << torque(i, d) << " N·m, expected " << t;
        ++wrong;
      }
    }
  EXPECT_EQ(summary.touching_pairs, e.touching) << "step " << step;

  const auto offsets = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.offsets);
  const auto slots = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.slots);
  long long flagged = 0;
  for (int i = 0; i < n; ++i)
    for (int s = offsets(i); s < offsets(i + 1); ++s) {
      const PairSlot& slot = slots(s);
      const auto h = history.find({i, slot.partner()});
      const Vec3 kept{slot.spring[0], slot.spring[1], slot.spring[2]};
      if (h == history.end()) {
        EXPECT_FALSE(slot.touching()) << "step " << step << ", pair " << i << "–" << slot.partner() << " is apart";
        EXPECT_EQ(norm(kept), 0) << "step " << step << ", pair " << i << "–" << slot.partner() << " keeps no spring apart";
        continue;
      }
      ++flagged;
      EXPECT_TRUE(slot.touching()) << "step " << step << ", pair " << i << "–" << slot.partner();
      // Both round a double spring to float, the two doubles equal to
      // round-off: the floats may differ by an ulp, 6e-8 of the value. Where
      // a sliding contact's spring is a small difference of terms of order
      // dt·|v_t| (1e-6 m here), its round-off is 1e-9 of those at most.
      EXPECT_LE(norm(kept - h->second.spring), 3e-7 * norm(h->second.spring) + 1e-15)
          << "step " << step << ", pair " << i << "–" << slot.partner();
      h->second.spring = kept;
    }
  EXPECT_EQ(flagged, static_cast<long long>(history.size())) << "step " << step << ": every touching pair is listed";
}

// 3000 beads as above, the first `large` of them of radius 3 mm instead:
// one of those lists some 60 pairs, more than a batch of lanes holds, which
// the walk takes a batch's worth at a time.
void expect_brute_force_sums(int large)
{
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> u(0.0, 0.02), r(0.5e-3, 1.5e-3), speed(-1, 1), spin(-500, 500), step(-40e-6, 40e-6);
  coupling::InitialParticles p;
  const int n = 3000;
  const double r_large = 3e-3;
  for (int i = 0; i < n; ++i) {
    p.position.push_back({u(random), u(random), u(random)});
    p.velocity.push_back({speed(random), speed(random), speed(random)});
    p.angular_velocity.push_back({spin(random), spin(random), spin(random)});
    p.radius.push_back(i < large ? r_large : r(random));
    p.material.push_back(i % 3 == 0 ? 1 : 0);
  }
  p.solids = solids;
  ParticleState state = coupling::upload_particles(p);
  const Real skin = 0.3e-3, lower[3] = {0, 0, 0}, upper[3] = {0.02, 0.02, 0.02};
  const Real r_max = large > 0 ? r_large : 1.5e-3;
  ContactSearch search(make_cell_grid(lower, upper, 2 * r_max + skin, n), skin, n);
  ASSERT_EQ(search.rebuild(state), 0);
  if (large > 0) {
    const auto offsets = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), search.list().offsets);
    int most = 0;
    for (int i = 0; i < n; ++i) most = std::max(most, offsets(i + 1) - offsets(i));
    ASSERT_GT(most, ContactLanes::capacity) << "the test needs a bead with more listed pairs than a batch holds";
  }
  MaterialPairTable pairs("test::pairs", 2, 2);
  const auto pairs_host = Kokkos::create_mirror_view(pairs);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) pairs_host(a, b) = table[a][b];
  Kokkos::deep_copy(pairs, pairs_host);
  CollisionSpectrum spectrum{1e-15, 4, View<long long*>("test::counts", 4 * 20)};
  const Real dt = 1e-6;

  std::map<std::pair<int, int>, History> history;
  long long impacts = 0;
  for (int k = 1; k <= 2; ++k) {
    if (k == 2) {  // every bead moved a little, within what the list allows
      const auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.position);
      for (int i = 0; i < n; ++i)
        for (int d = 0; d < 3; ++d) x(i, d) += step(random);
      Kokkos::deep_copy(state.position, x);
      ASSERT_FALSE(search.needs_rebuild(state));
    }
    const std::size_t before = history.size();
    const Expected e = brute_force(state, dt, spectrum.lowest_energy, history);
    const ContactSummary summary = particle_contact_forces(state, search.list(), pairs, dt, spectrum);
    ASSERT_GT(e.touching, 5 * n) << "the test needs a dense set of contacts";
    if (k == 2) {
      EXPECT_GT(e.fresh, 100) << "the test needs contacts that begin";
      EXPECT_GT(static_cast<long long>(before) + e.fresh - static_cast<long long>(history.size()), 100) << "and contacts that end";
    }
    impacts += e.impacts;
    expect_same(state, search.list(), summary, e, history, k);
    EXPECT_EQ(counted_impacts(spectrum), impacts) << "step " << k;
  }
}

TEST(ParticleContactForces, EqualTheLawSummedOverEveryTouchingPairByBruteForce) { expect_brute_force_sums(0); }

TEST(ParticleContactForces, EqualTheBruteForceSumsWithBeadsListingMorePairsThanABatch) { expect_brute_force_sums(4); }

}  // namespace
}  // namespace millsim
