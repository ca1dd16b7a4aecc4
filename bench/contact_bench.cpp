// Contact search (cell sort + neighbour list) and contact forces of a dense
// bed against particle count, N = 1e4 to 1e6 (Google Benchmark). The bed is a
// face-centred cubic packing of 2.5 mm beads compressed by 1%, so every bead
// has its 12 neighbours in contact: the force kernel's worst case.

#include "kernels/contact_forces.hpp"
#include "solver/coupling/particle_transfer.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

using namespace millsim;

constexpr Real radius = 1.25e-3;

struct Bed {
  ParticleState state;
  CellGrid grid;
};

// spacing: nearest-neighbour distance over the diameter (0.99: compressed,
// every neighbour touching; 1.02: 2% gaps, every neighbour listed but none
// touching).
Bed fcc_bed(std::int64_t n, Real spacing)
{
  const int cells = static_cast<int>(std::ceil(std::cbrt(n / 4.0)));
  const Real a = std::sqrt(2.0) * 2 * radius * spacing;
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  coupling::InitialParticles p;
  for (int k = 0; k < cells && static_cast<std::int64_t>(p.radius.size()) < n; ++k)
    for (int j = 0; j < cells && static_cast<std::int64_t>(p.radius.size()) < n; ++j)
      for (int i = 0; i < cells && static_cast<std::int64_t>(p.radius.size()) < n; ++i)
        for (const auto& b : basis) {
          if (static_cast<std::int64_t>(p.radius.size()) >= n) break;
          p.position.push_back({(i + b[0]) * a + radius, (j + b[1]) * a + radius, (k + b[2]) * a + radius});
          p.velocity.push_back({0, 0, 0});
          p.radius.push_back(radius);
          p.material.push_back(0);
        }
  p.solids = {SolidMaterial{3900, 0, 2e5}};
  const Real lower[3] = {0, 0, 0}, upper[3] = {cells * a + 2 * radius, cells * a + 2 * radius, cells * a + 2 * radius};
  return {coupling::upload_particles(p), make_cell_grid(lower, upper, 2.3 * radius * 1.3, p.radius.size())};
}

void ContactSearchRebuild(benchmark::State& state)
{
  Bed bed = fcc_bed(state.range(0), 0.99);
  ContactSearch search(bed.grid, 0.3 * radius, bed.state.size());
  for (auto _ : state) {
    search.rebuild(bed.state);
    Kokkos::fence();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(ContactSearchRebuild)->RangeMultiplier(10)->Range(10000, 1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

void contact_forces(benchmark::State& state, Real spacing)
{
  Bed bed = fcc_bed(state.range(0), spacing);
  ContactSearch search(bed.grid, 0.3 * radius, bed.state.size());
  search.rebuild(bed.state);
  MaterialPairTable pairs("bench::pairs", 1, 1);
  auto host = Kokkos::create_mirror_view(pairs);
  host(0, 0) = {0.5, 2.0 / 7.0, 0.0, 0.11, 0.01};
  Kokkos::deep_copy(pairs, host);
  CollisionSpectrum spectrum{1e-15, 10, View<long long*>("bench::spectrum", 160)};
  long long contacts = 0;
  for (auto _ : state) {
    contacts = particle_contact_forces(bed.state, search.list(), pairs, 1e-6, spectrum).touching_pairs;
  }
  int listed = 0;
  Kokkos::deep_copy(listed, Kokkos::subview(search.list().offsets, bed.state.size()));
  state.SetItemsProcessed(state.iterations() * state.range(0));
  // Coordination number: each touching pair gives a contact to both spheres.
  state.counters["contacts_per_particle"] = 2.0 * static_cast<double>(contacts) / state.range(0);
  state.counters["listed_pairs_per_particle"] = static_cast<double>(listed) / state.range(0);
}

void ParticleContactForces(benchmark::State& state) { contact_forces(state, 0.99); }
BENCHMARK(ParticleContactForces)->RangeMultiplier(10)->Range(10000, 1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same lattice with 2% gaps: the cost of walking the list alone.
void ListedButApart(benchmark::State& state) { contact_forces(state, 1.02); }
BENCHMARK(ListedButApart)->RangeMultiplier(10)->Range(10000, 1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
