// A frame's particle fields come out in id order whatever order the device
// holds them in (the contact search reorders by cell), a block of rows at a
// time: a state uploaded in id order, then held in reverse, gives back its
// inputs through particle_snapshot's deferred fields.

#include "kernels/state_gather.hpp"
#include "solver/coupling/particle_transfer.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace millsim {
namespace {

// The same particles with their rows in reverse order, ids with them. (A
// free function: a CUDA extended lambda cannot be defined in a TEST body,
// a private member function.)
ParticleState reversed_rows(const ParticleState& state)
{
  const std::size_t n = state.size();
  ParticleState reversed(n, state.solids.extent(0));
  Kokkos::deep_copy(reversed.solids, state.solids);
  const auto x = state.position, x_r = reversed.position;
  const auto v = state.velocity, v_r = reversed.velocity;
  const auto id = state.id, id_r = reversed.id, m = state.material, m_r = reversed.material;
  Kokkos::parallel_for(
      "test::reverse", range(n), KOKKOS_LAMBDA(const int i) {
        const int j = static_cast<int>(n) - 1 - i;
        for (int d = 0; d < 4; ++d) x_r(j, d) = x(i, d);
        for (int d = 0; d < 3; ++d) v_r(j, d) = v(i, d);
        id_r(j) = id(i);
        m_r(j) = m(i);
      });
  return reversed;
}

TEST(StateGather, SnapshotFieldsComeOutInIdOrderBlockByBlock)
{
  const std::size_t n = io::frame_block_rows + 5;  // a full block and a part
  coupling::InitialParticles p;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(i);
    p.position.push_back({s, 2 * s, -s});
    p.velocity.push_back({0.5 * s, 0, 1});
    p.radius.push_back(1e-3 * (1 + static_cast<double>(i % 7)));
    p.material.push_back(static_cast<int>(i % 3));
  }
  p.solids = {SolidMaterial{3900, 0, 0}, SolidMaterial{2500, 0, 0}, SolidMaterial{7800, 0, 0}};
  const ParticleState state = coupling::upload_particles(p);
  const ParticleState reversed = reversed_rows(state);
  const io::PointSet points = coupling::particle_snapshot(reversed);
  ASSERT_EQ(points.size(), n);

  auto read = [&](const io::Field& field, std::size_t first, std::size_t count) {
    io::Field out;
    out.components = field.components;
    field.fill_rows(first, count, out);
    return out;
  };
  std::size_t wrong = 0;
  for (std::size_t first = 0; first < n; first += io::frame_block_rows) {
    const std::size_t count = std::min(io::frame_block_rows, n - first);
    const io::Field position = read(points.deferred_positions, first, count);
    ASSERT_EQ(position.values.size(), 3 * count);
    for (std::size_t k = 0; k < count; ++k)
      for (int d = 0; d < 3; ++d) wrong += position.values[3 * k + static_cast<std::size_t>(d)] != p.position[first + k][static_cast<std::size_t>(d)];
    for (const io::Field& field : points.point_fields) {
      const io::Field block = read(field, first, count);
      for (std::size_t k = 0; k < count; ++k) {
        const std::size_t i = first + k;
        if (field.name == "velocity") wrong += block.values[3 * k] != p.velocity[i][0] || block.values[3 * k + 2] != 1;
        if (field.name == "radius") wrong += block.values[k] != p.radius[i];
        if (field.name == "id") wrong += block.integers[k] != static_cast<int>(i);
        if (field.name == "material") wrong += block.integers[k] != p.material[i];
        if (field.name == "mass") {
          // ρ·4/3·π·r³ of the particle's material: a few roundings apart.
          const double r = p.radius[i], m = p.solids[static_cast<std::size_t>(p.material[i])].density * 4.0 / 3.0 * M_PI * r * r * r;
          wrong += std::abs(block.values[k] - m) > 1e-15 * m;
        }
      }
    }
  }
  EXPECT_EQ(wrong, 0u);
}

}  // namespace
}  // namespace millsim
