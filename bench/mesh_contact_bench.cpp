// Sphere–triangle contacts in the HIG5 (Google Benchmark): beads of 2.5 mm
// on an FCC lattice filling the chamber of the generated mill around the
// discs, grown 1% so that the beads next to a surface press on it, with the
// agitator turned to a non-zero angle. N = 1e4 to 3e5 beads: the chamber
// height grows with N (the default HIG5 holds about 3e5 of them).

#include "geometry/hig5_mill.hpp"
#include "kernels/mesh_contact.hpp"
#include "solver/coupling/mesh_upload.hpp"
#include "solver/coupling/particle_transfer.hpp"
#include "solver/dem/mesh_parts.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

using namespace millsim;

constexpr Real radius = 1.25e-3;

void MeshContactForces(benchmark::State& state)
{
  const std::int64_t n = state.range(0);
  geometry::Hig5Dimensions d;
  // Discs every 39 mm as in the HIG5; enough of the chamber for n beads
  // (about 55 beads per cm of height at this packing).
  d.chamber_height = std::max(0.06, 0.02 + n / 5.5e5);
  d.disc_count = std::max(1, static_cast<int>((d.chamber_height - 0.03) / d.disc_spacing) + 1);
  const geometry::Hig5Mill mill = geometry::make_hig5_mill(d);
  std::vector<dem::MeshPart> parts{{mill.casing, 0, {}}, {mill.shaft, 0, {}}};
  for (const auto& disc : mill.discs) parts.push_back({disc, 0, {}});
  const dem::MeshClearance clearance(parts);

  coupling::InitialParticles p;
  const Real a = std::sqrt(2.0) * 2 * radius * 1.001;
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (double z = radius; z < d.chamber_height && static_cast<std::int64_t>(p.radius.size()) < n; z += a)
    for (double y = -0.075; y < 0.075; y += a)
      for (double x = -0.075; x < 0.075; x += a)
        for (const auto& b : basis) {
          const scene::Vector3 site{x + b[0] * a, y + b[1] * a, z + b[2] * a};
          if (static_cast<std::int64_t>(p.radius.size()) >= n || std::hypot(site[0], site[1]) > 0.075 || site[2] > d.chamber_height ||
              !clearance.clear(site, radius))
            continue;
          p.position.push_back(site);
          p.velocity.push_back({0, 0, 0});
          p.radius.push_back(radius * 1.01);
          p.material.push_back(0);
        }
  p.solids = {SolidMaterial{3900, 0, 2e5}};
  const ParticleState beads = coupling::upload_particles(p);

  std::vector<coupling::MeshPartInput> inputs;
  for (const auto& part : parts) inputs.push_back({&part.mesh, 0, 0, 2e5, {0, 0, 0}, {0, 0, 1}, &part != &parts.front()});  // the casing stands
  MeshWalls walls = coupling::upload_mesh_walls(inputs, radius * 1.01, 0.3 * radius * 1.01, 1e-13);  // the default skin_ratio
  coupling::HostParts host;
  std::vector<double> angle(parts.size(), 0.3), omega(parts.size(), 31.4);
  angle[0] = omega[0] = 0;  // the casing stands
  coupling::set_part_motion(walls, host, angle, omega);
  MeshContacts contacts;
  View<int*> unsorted("bench::identity", beads.size());  // no rebuild: every particle keeps its index
  Kokkos::parallel_for(
      "bench::identity", range(beads.size()), KOKKOS_LAMBDA(const int i) { unsorted(i) = i; });
  contacts.update(beads, walls, unsorted);
  MaterialPairTable pairs("bench::pairs", 1, 1);
  auto host_pairs = Kokkos::create_mirror_view(pairs);
  host_pairs(0, 0) = {0.5, 2.0 / 7.0, 0.0, 0.5, 0.01};
  Kokkos::deep_copy(pairs, host_pairs);

  long long touching = 0;
  for (auto _ : state) touching = mesh_contact_forces(beads, walls, contacts, pairs, 1e-6).contacts.wall_contacts;
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(beads.size()));
  state.counters["beads"] = static_cast<double>(beads.size());
  state.counters["mesh_contacts_per_particle"] = static_cast<double>(touching) / static_cast<double>(beads.size());
  state.counters["triangles"] = static_cast<double>(mill.triangle_count());
}
BENCHMARK(MeshContactForces)->Arg(10000)->Arg(30000)->Arg(100000)->Arg(300000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
