// Contact search against brute force: the cell grid covers the domain, the
// rebuild orders the particles by cell and then by former index, the half
// neighbour list holds exactly the pairs within contact distance plus
// skin, once each; spring histories follow their pair through a rebuild that
// reorders the particles (negated when the owner changes); and the colour
// classes of the force sweep never let two parallel units write to one
// particle.

#include "kernels/contact_forces.hpp"
#include "kernels/contact_search.hpp"
#include "solver/coupling/particle_transfer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <map>
#include <random>
#include <set>

namespace millsim {
namespace {

TEST(CellGrid, CoversTheDomainWithCellsNoSmallerThanAsked)
{
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> length(0.01, 0.5), size(1e-3, 2e-2);
  for (int trial = 0; trial < 2000; ++trial) {
    const Real lower[3] = {-0.1, 0.0, 0.2};
    const Real upper[3] = {lower[0] + length(random), lower[1] + length(random), lower[2] + length(random)};
    const Real min_size = size(random);
    const CellGrid g = make_cell_grid(lower, upper, min_size, 1000);
    EXPECT_GE(g.cell_size, min_size);
    for (int d = 0; d < 3; ++d) EXPECT_GE(g.dims[d] * g.cell_size, upper[d] - lower[d]) << "trial " << trial << " axis " << d;
    EXPECT_LE(static_cast<double>(g.cell_count()), std::max(8.0 * 1000, 32768.0));
  }
}

coupling::InitialParticles random_particles(int n, unsigned seed)
{
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> u(0.0, 0.02), r(0.5e-3, 1.5e-3);
  coupling::InitialParticles p;
  for (int i = 0; i < n; ++i) {
    p.position.push_back({u(random), u(random), u(random)});
    p.velocity.push_back({0, 0, 0});
    p.radius.push_back(r(random));
    p.material.push_back(0);
  }
  p.solids = {SolidMaterial{1000, 0, 0}};
  return p;
}

// Pairs {lower id, higher id} in the list, from the device; `slots` counts
// the slots, so that a pair listed twice shows up.
std::set<std::pair<int, int>> listed_pairs(const ParticleState& state, const NeighborList& list, std::size_t& slots)
{
  auto offsets = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.offsets);
  auto listed = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.slots);
  auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.id);
  std::set<std::pair<int, int>> pairs;
  slots = 0;
  for (std::size_t i = 0; i < state.size(); ++i)
    for (int s = offsets(i); s < offsets(i + 1); ++s) {
      const int j = listed(s).partner();
      EXPECT_GT(j, static_cast<int>(i)) << "a half list holds each pair under its lower index";
      pairs.insert(std::minmax(id(i), id(j)));
      ++slots;
    }
  return pairs;
}

// The kernels of these tests are free functions: a CUDA extended lambda
// cannot be defined in a TEST body, which is a private member function.

// Every listed slot's spring set to (owner's id, partner's id, 1), touching.
void label_springs(const NeighborList& list, const View<int*>& id)
{
  Kokkos::parallel_for(
      "test::label_springs", range(id.extent(0)), KOKKOS_LAMBDA(const int i) {
        for (int s = list.offsets(i); s < list.offsets(i + 1); ++s) {
          PairSlot& slot = list.slots(s);
          slot.spring[0] = static_cast<float>(id(i));  // ids below 2^24: exact in a float
          slot.spring[1] = static_cast<float>(id(slot.partner()));
          slot.spring[2] = 1;
          slot.set_touching(true);
        }
      });
}

// Every particle moved by (dx, 0, dz), particle 0 by (first_dx, 0, dz).
void shift(const View<Real* [4]>& x, Real dx, Real dz, Real first_dx)
{
  Kokkos::parallel_for(
      "test::shift", range(x.extent(0)), KOKKOS_LAMBDA(const int i) {
        x(i, 0) += i == 0 ? first_dx : dx;
        x(i, 2) += dz;
      });
}

// Every particle moved by dx along x, wrapped into [0, length).
void shift_around(const View<Real* [4]>& x, Real dx, Real length)
{
  Kokkos::parallel_for(
      "test::shift_around", range(x.extent(0)), KOKKOS_LAMBDA(const int i) {
        const Real moved = x(i, 0) + dx;
        x(i, 0) = moved < length ? moved : moved - length;
      });
}

// A search over the 2 cm box of random_particles, for particles of radius ≤ 1.5 mm.
ContactSearch box_search(const coupling::InitialParticles& p, Real skin)
{
  const Real lower[3] = {0, 0, 0}, upper[3] = {0.02, 0.02, 0.02};
  return ContactSearch(make_cell_grid(lower, upper, 2 * 1.5e-3 + skin, p.radius.size()), skin, p.radius.size());
}

TEST(ContactSearch, ListsExactlyThePairsWithinReachOnce)
{
  const auto p = random_particles(600, 5);
  ParticleState state = coupling::upload_particles(p);
  const Real skin = 0.3e-3;
  ContactSearch search = box_search(p, skin);
  EXPECT_TRUE(search.needs_rebuild(state)) << "the first call always builds";
  EXPECT_EQ(search.rebuild(state), 0);
  std::set<std::pair<int, int>> expected;
  for (int i = 0; i < 600; ++i)
    for (int j = i + 1; j < 600; ++j) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k) d2 += (p.position[i][k] - p.position[j][k]) * (p.position[i][k] - p.position[j][k]);
      const double reach = p.radius[i] + p.radius[j] + skin;
      if (d2 < reach * reach) expected.insert({i, j});
    }
  EXPECT_GT(expected.size(), 100u) << "the test needs pairs";
  std::size_t slots = 0;
  EXPECT_EQ(listed_pairs(state, search.list(), slots), expected);
  EXPECT_EQ(slots, expected.size()) << "no pair listed twice";
  EXPECT_FALSE(search.needs_rebuild(state)) << "nothing moved";
}

// The displacement check against its definition: a rebuild is due once some
// particle is farther than half the skin (less the growth of the radii) from
// where the last build saw it. Each particle tried in turn, moved by 0.999 and
// by 1.001 of the allowance along a slanted direction: the 0.1% margins (150
// nm here) are far above the check's rounding of its float reference
// positions (2⁻²⁴ of |x| + |y| + |z| ≤ 6 cm, 4 nm), so each answer is exact.
// The particles cover several of the check's blocks of 1024 and a partial one.
TEST(ContactSearch, AsksForARebuildExactlyWhenAParticleHasMovedHalfTheSkin)
{
  const auto p = random_particles(3000, 11);
  ParticleState state = coupling::upload_particles(p);
  const Real skin = 0.3e-3;
  ContactSearch search = box_search(p, skin);
  search.rebuild(state);
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.position);
  const auto original = Kokkos::create_mirror(state.position);
  Kokkos::deep_copy(original, host);
  const Real direction[3] = {2.0 / 7.0, -3.0 / 7.0, 6.0 / 7.0};  // a unit vector
  const auto moved = [&](int k, Real distance, Real growth) {
    Kokkos::deep_copy(host, original);
    for (int d = 0; d < 3; ++d) host(k, d) += distance * direction[d];
    Kokkos::deep_copy(state.position, host);
    return search.needs_rebuild(state, growth);
  };
  const Real half = 0.5 * skin;
  for (int k : {0, 1, 1023, 1024, 2047, 2048, 2500, 2999}) {
    EXPECT_FALSE(moved(k, 0.999 * half, 0)) << "particle " << k;
    EXPECT_TRUE(moved(k, 1.001 * half, 0)) << "particle " << k;
    EXPECT_TRUE(moved(k, -1.001 * half, 0)) << "particle " << k;
    // Growth of the radii since the build takes its share of the skin.
    EXPECT_FALSE(moved(k, 0.999 * (half - 0.2 * skin), 0.2 * skin)) << "particle " << k;
    EXPECT_TRUE(moved(k, 1.001 * (half - 0.2 * skin), 0.2 * skin)) << "particle " << k;
    EXPECT_TRUE(moved(k, std::numeric_limits<Real>::quiet_NaN(), 0)) << "particle " << k << " at NaN";
  }
  EXPECT_TRUE(moved(0, 0, half)) << "growth of the whole half skin";
  EXPECT_FALSE(moved(0, 0, 0)) << "nothing moved";
}

// The rebuild's order against a sort done here: by cell (the cell computed
// from the grid), then by the index before the rebuild, with cell_start at
// the first particle of each cell, and the same again after the particles
// moved (the second sort starts from the first one's order). Many particles
// share a cell here (2000 in 6³ cells), so the order within a cell, which the
// kernel restores after placing them with atomics, is tested too.
TEST(ContactSearch, RebuildSortsByCellThenByFormerIndex)
{
  auto p = random_particles(2000, 4);
  ParticleState state = coupling::upload_particles(p);
  const Real lower[3] = {0, 0, 0}, upper[3] = {0.02, 0.02, 0.02};
  const CellGrid grid = make_cell_grid(lower, upper, 3.3e-3, p.radius.size());
  ContactSearch search(grid, 0.3e-3, p.radius.size());
  for (int round = 0; round < 2; ++round) {
    auto before = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.position);
    const auto cell_of = [&](int i) {
      int c[3];
      for (int d = 0; d < 3; ++d)
        c[d] = std::clamp(static_cast<int>((before(i, d) - grid.lower[d]) / grid.cell_size), 0, grid.dims[d] - 1);
      return c[0] + grid.dims[0] * (c[1] + grid.dims[1] * c[2]);
    };
    std::vector<std::pair<int, int>> expected;  // (cell, former index) in order
    for (int i = 0; i < 2000; ++i) expected.push_back({cell_of(i), i});
    std::sort(expected.begin(), expected.end());
    ASSERT_EQ(search.rebuild(state), 0);
    auto permutation = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), search.permutation());
    auto cell_start = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), search.list().cell_start);
    for (int k = 0; k < 2000; ++k) ASSERT_EQ(permutation(k), expected[k].second) << "round " << round << ", place " << k;
    for (int c = 0; c <= grid.cell_count(); ++c) {
      const auto first = std::lower_bound(expected.begin(), expected.end(), std::make_pair(c, -1)) - expected.begin();
      ASSERT_EQ(cell_start(c), first) << "round " << round << ", cell " << c;
    }
    shift_around(state.position, 0.007, 0.02);
  }
}

TEST(ContactSearch, SpringHistoryFollowsItsPairThroughARebuild)
{
  const auto p = random_particles(400, 9);
  ParticleState state = coupling::upload_particles(p);
  const Real skin = 0.6e-3;
  ContactSearch search = box_search(p, skin);
  search.rebuild(state);
  // Give every listed slot a spring value made from its pair's ids: (owner,
  // partner, 1). A pair whose owner changes in the rebuild must come back
  // negated, (-partner, -owner, -1) seen from the new owner.
  label_springs(search.list(), state.id);
  // Move every particle by less than half the skin along x (so every listed
  // pair stays within reach), and force a rebuild by moving one far.
  shift(state.position, 0.2 * skin, 0, 0.6 * skin);
  ASSERT_TRUE(search.needs_rebuild(state));
  search.rebuild(state);
  auto offsets = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), search.list().offsets);
  auto listed = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), search.list().slots);
  auto ids = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.id);
  int carried = 0, flipped = 0;
  for (std::size_t i = 0; i < state.size(); ++i)
    for (int s = offsets(i); s < offsets(i + 1); ++s) {
      const PairSlot& slot = listed(s);
      if (slot.spring[2] == 0) {  // a pair that came into reach: no history
        EXPECT_FALSE(slot.touching());
        continue;
      }
      ++carried;
      EXPECT_TRUE(slot.touching());
      const float sign = slot.spring[2];
      if (sign < 0) ++flipped;
      EXPECT_EQ(sign * slot.spring[0], sign > 0 ? ids(i) : ids(slot.partner()));
      EXPECT_EQ(sign * slot.spring[1], sign > 0 ? ids(slot.partner()) : ids(i));
    }
  EXPECT_GT(carried, 100);
  EXPECT_GT(flipped, 0) << "the test must include pairs whose owner changed";
  auto first_id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.id);
  bool reordered = false;
  for (std::size_t i = 0; i < state.size(); ++i) reordered = reordered || first_id(i) != static_cast<int>(i);
  EXPECT_TRUE(reordered) << "the rebuild sorted the particles by cell";
}

}  // namespace
}  // namespace millsim

namespace millsim {
namespace {

// The colour classes' promise, checked on the list itself for both schemes:
// within one class no two units write to the same particle, where a unit
// writes to its own particles and to the partners they list. And every
// particle is in exactly one unit.
void expect_disjoint_units(const ParticleState& state, const NeighborList& list, const CellColouring& colouring)
{
  auto offsets = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.offsets);
  auto slots = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.slots);
  auto cell_start = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.cell_start);
  std::vector<int> visited(state.size(), 0);
  for (int k = 0; k < colouring.colours(); ++k) {
    std::map<int, int> writer;  // particle -> unit of this class that writes it
    for (int q = 0; q < colouring.size(k); ++q) {
      int first = 0, last = 0;
      colouring.unit(k, q, first, last);
      for (int i = cell_start(first); i < cell_start(last); ++i) {
        ++visited[i];
        std::vector<int> written{i};
        for (int s = offsets(i); s < offsets(i + 1); ++s) written.push_back(slots(s).partner());
        for (int p : written) {
          const auto [it, fresh] = writer.emplace(p, q);
          EXPECT_TRUE(fresh || it->second == q) << "class " << k << ": units " << it->second << " and " << q << " both write particle " << p;
        }
      }
    }
  }
  for (std::size_t i = 0; i < visited.size(); ++i) EXPECT_EQ(visited[i], 1) << "particle " << i;
}

TEST(CellColouring, UnitsOfOneClassNeverWriteToTheSameParticle)
{
  // Dense enough that most cells hold several particles with partners in
  // every neighbouring cell; a small grid, so boundaries matter.
  const auto p = random_particles(3000, 21);
  ParticleState state = coupling::upload_particles(p);
  const Real skin = 0.3e-3;
  ContactSearch search = box_search(p, skin);
  search.rebuild(state);
  CellColouring colouring = search.list().colouring;
  ASSERT_GE(colouring.nz, 4);
  colouring.layers = true;
  expect_disjoint_units(state, search.list(), colouring);
  colouring.layers = false;  // the device scheme, checked here on the host
  expect_disjoint_units(state, search.list(), colouring);
}

}  // namespace
}  // namespace millsim

namespace millsim {
namespace {

// Each listed contact's history set to (its particle's id, its wall, 0),
// touching (a free function: see label_springs).
void label_wall_history(const WallContacts& contacts, const View<int*>& id)
{
  const auto listed = contacts.particles();
  const auto offsets = contacts.offsets();
  const auto history = contacts.contacts();
  Kokkos::parallel_for(
      "test::label_wall_history", range(contacts.count()), KOKKOS_LAMBDA(const int q) {
        for (int e = offsets(q); e < offsets(q + 1); ++e) {
          const int k = history(e).wall();
          history(e) = WallContact{{static_cast<float>(id(listed(q))), static_cast<float>(k), 0}, history(e).link | 1u};
        }
      });
}

// (id, wall) of every listed contact, with its history.
std::map<std::pair<int, int>, WallContact> listed_wall_contacts(const WallContacts& contacts, const View<int*>& id)
{
  auto ids = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), id);
  auto near = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), contacts.particles());
  auto offsets = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), contacts.offsets());
  auto history = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), contacts.contacts());
  std::map<std::pair<int, int>, WallContact> listed;
  for (int q = 0; q < contacts.count(); ++q) {
    if (q > 0) {
      EXPECT_LT(near(q - 1), near(q)) << "candidates in increasing index order";
    }
    EXPECT_LT(offsets(q), offsets(q + 1)) << "a candidate is near at least one wall";
    for (int e = offsets(q); e < offsets(q + 1); ++e) {
      if (e > offsets(q)) {
        EXPECT_LT(history(e - 1).wall(), history(e).wall()) << "a candidate's walls in order";
      }
      listed[{ids(near(q)), history(e).wall()}] = history(e);
    }
  }
  return listed;
}

TEST(WallContacts, HistoryFollowsItsParticleAndWallThroughARebuild)
{
  // Random particles in a 2 cm box, with a floor at z = 0 and a side wall at
  // x = 0: each particle within the skin of a wall is listed with a history
  // for that wall only (the corner's particles for both). Label each history
  // with its particle's id and wall, reorder the particles with a rebuild,
  // and check the labels came along (and that pairs newly near start empty).
  const auto p = random_particles(2000, 33);
  ParticleState state = coupling::upload_particles(p);
  const Real skin = 0.6e-3;
  ContactSearch search = box_search(p, skin);
  View<AnalyticWall*> walls("test::floor_and_side", 2);
  auto host_walls = Kokkos::create_mirror_view(walls);
  host_walls(0) = AnalyticWall{WallShape::plane, {0, 0, 0}, {0, 0, 1}, 0, 0, 0, 0, 0};
  host_walls(1) = AnalyticWall{WallShape::plane, {0, 0, 0}, {1, 0, 0}, 0, 0, 0, 0, 0};
  Kokkos::deep_copy(walls, host_walls);
  // Whether a particle is within `margin` of wall k, on the host.
  auto host_x = Kokkos::create_mirror_view(state.position);
  auto host_id = Kokkos::create_mirror_view(state.id);
  const auto expected_pairs = [&](Real margin) {
    Kokkos::deep_copy(host_x, state.position);
    Kokkos::deep_copy(host_id, state.id);
    std::set<std::pair<int, int>> pairs;
    for (std::size_t i = 0; i < state.size(); ++i) {
      if (host_x(i, 2) < host_x(i, 3) + margin) pairs.insert({host_id(i), 0});
      if (host_x(i, 0) < host_x(i, 3) + margin) pairs.insert({host_id(i), 1});
    }
    return pairs;
  };
  WallContacts contacts(2);
  search.rebuild(state);
  contacts.update(state, walls, skin, search.permutation());
  label_wall_history(contacts, state.id);
  std::set<std::pair<int, int>> labelled;
  for (const auto& [key, contact] : listed_wall_contacts(contacts, state.id)) labelled.insert(key);
  ASSERT_EQ(labelled, expected_pairs(skin));
  ASSERT_GT(labelled.size(), 40u);

  // Move everything down and towards the side wall by 0.3 skin (more
  // particles come near both), then force a rebuild with one particle moved far.
  shift(state.position, -0.3 * skin, -0.3 * skin, -0.6 * skin);
  ASSERT_TRUE(search.needs_rebuild(state));
  search.rebuild(state);
  contacts.update(state, walls, skin, search.permutation());
  const auto listed = listed_wall_contacts(contacts, state.id);
  std::set<std::pair<int, int>> keys;
  int kept = 0, fresh = 0, corner = 0;
  std::map<int, int> walls_of;
  for (const auto& [key, contact] : listed) {
    keys.insert(key);
    if (++walls_of[key.first] == 2) ++corner;
    EXPECT_EQ(contact.wall(), key.second);
    if (labelled.count(key)) {
      ++kept;
      EXPECT_EQ(contact.spring[0], static_cast<float>(key.first));
      EXPECT_EQ(contact.spring[1], static_cast<float>(key.second));
      EXPECT_TRUE(contact.touching());
    } else {
      ++fresh;
      EXPECT_EQ(contact.spring[0], 0.0f);
      EXPECT_EQ(contact.spring[1], 0.0f);
      EXPECT_FALSE(contact.touching());
    }
  }
  EXPECT_EQ(keys, expected_pairs(skin)) << "exactly the pairs within the skin are listed";
  EXPECT_EQ(kept, static_cast<int>(labelled.size())) << "every pair near its wall before is nearer now";
  EXPECT_GT(fresh, 0) << "the test must include pairs that came near a wall";
  EXPECT_GT(corner, 0) << "the test must include particles near both walls";
}

}  // namespace
}  // namespace millsim
