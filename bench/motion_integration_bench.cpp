// Cost of one velocity-Verlet step (kick, drift, clear forces, kick) and of
// the whole-system diagnostics reduction, against particle count. Reported
// as particle-steps per second so different N compare directly.

#include "kernels/motion_integration.hpp"
#include "kernels/state_diagnostics.hpp"
#include "solver/coupling/particle_transfer.hpp"

#include <benchmark/benchmark.h>

namespace {

millsim::ParticleState lattice_state(std::int64_t n)
{
  millsim::coupling::InitialParticles p;
  for (std::int64_t i = 0; i < n; ++i) {
    p.position.push_back({0.003 * (i % 100), 0.003 * ((i / 100) % 100), 0.003 * (i / 10000)});
    p.velocity.push_back({0.1, 0.0, -0.2});
    p.radius.push_back(1.25e-3);
    p.material.push_back(0);
  }
  p.solids = {millsim::SolidMaterial{3900, 0, 0}};
  return millsim::coupling::upload_particles(p);
}

void VelocityVerletStep(benchmark::State& state)
{
  const auto particles = lattice_state(state.range(0));
  const millsim::Vector3 g{0, 0, -9.81};
  for (auto _ : state) {
    millsim::half_kick(particles, g, 1e-6);
    millsim::drift(particles, 1e-6);
    millsim::clear_forces(particles);
    millsim::half_kick(particles, g, 1e-6);
    Kokkos::fence();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(VelocityVerletStep)->RangeMultiplier(10)->Range(10000, 1000000)->Unit(benchmark::kMicrosecond)->UseRealTime();

// The step a run takes when nothing reads the full-step velocities: the
// closing half kick deferred into the opening one (one kick and drift), then
// the forces cleared.
void LeapfrogStep(benchmark::State& state)
{
  const auto particles = lattice_state(state.range(0));
  const millsim::Vector3 g{0, 0, -9.81};
  for (auto _ : state) {
    millsim::kick_and_drift(particles, g, 1e-6, true);
    millsim::clear_forces(particles);
    Kokkos::fence();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(LeapfrogStep)->RangeMultiplier(10)->Range(10000, 1000000)->Unit(benchmark::kMicrosecond)->UseRealTime();

void ParticleTotals(benchmark::State& state)
{
  const auto particles = lattice_state(state.range(0));
  const millsim::Vector3 g{0, 0, -9.81};
  for (auto _ : state) benchmark::DoNotOptimize(millsim::particle_totals(particles, g));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(ParticleTotals)->RangeMultiplier(10)->Range(10000, 1000000)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
