#include "particle_transfer.hpp"

#include "kernels/state_gather.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace millsim::coupling {

ParticleState upload_particles(const InitialParticles& initial)
{
  const std::size_t n = initial.radius.size();
  ParticleState state(n, initial.solids.size());
  auto position = Kokkos::create_mirror_view(state.position);
  auto velocity = Kokkos::create_mirror_view(state.velocity);
  auto spin = Kokkos::create_mirror_view(state.angular_velocity);
  auto material = Kokkos::create_mirror_view(state.material);
  auto id = Kokkos::create_mirror_view(state.id);
  auto solids = Kokkos::create_mirror_view(state.solids);
  for (std::size_t k = 0; k < initial.solids.size(); ++k) solids(k) = initial.solids[k];
  for (std::size_t i = 0; i < n; ++i) {
    if (initial.material[i] < 0 || static_cast<std::size_t>(initial.material[i]) >= initial.solids.size())
      throw std::invalid_argument("upload_particles: particle " + std::to_string(i) + " has material " +
                                  std::to_string(initial.material[i]) + ", beyond the " + std::to_string(initial.solids.size()) +
                                  " solid materials given");
    for (int d = 0; d < 3; ++d) {
      position(i, d) = initial.position[i][d];
      velocity(i, d) = initial.velocity[i][d];
      spin(i, d) = initial.angular_velocity.empty() ? 0.0 : initial.angular_velocity[i][d];
    }
    position(i, 3) = initial.radius[i];
    material(i) = initial.material[i];
    id(i) = static_cast<int>(i);
  }
  Kokkos::deep_copy(state.position, position);
  Kokkos::deep_copy(state.velocity, velocity);
  Kokkos::deep_copy(state.angular_velocity, spin);
  Kokkos::deep_copy(state.material, material);
  Kokkos::deep_copy(state.id, id);
  Kokkos::deep_copy(state.solids, solids);
  Kokkos::fence();
  return state;
}

namespace {

// What the deferred fields of one snapshot share: the row of each id, and
// one block of gathered rows per width on the device and its host mirror
// (the same view on a host backend), allocated once per frame.
struct FrameRows {
  View<int*> row;        // row(id): where the state holds that id
  View<Real**> vectors;  // frame_block_rows × 3
  View<Real**> scalars;  // frame_block_rows × 1
  View<int*> integers;   // frame_block_rows
  View<Real**>::host_mirror_type vectors_host, scalars_host;
  View<int*>::host_mirror_type integers_host;
};
using SharedRows = std::shared_ptr<const FrameRows>;

SharedRows frame_rows(const ParticleState& state)
{
  const std::size_t block = std::min(io::frame_block_rows, state.size());
  FrameRows rows{View<int*>("millsim::frame_row_of_id", state.size()), View<Real**>("millsim::frame_vectors", block, 3),
                 View<Real**>("millsim::frame_scalars", block, 1), View<int*>("millsim::frame_integers", block), {}, {}, {}};
  rows.vectors_host = Kokkos::create_mirror_view(rows.vectors);
  rows.scalars_host = Kokkos::create_mirror_view(rows.scalars);
  rows.integers_host = Kokkos::create_mirror_view(rows.integers);
  rows_by_id(state.id, rows.row);
  return std::make_shared<const FrameRows>(rows);
}

// A field in id order, gathered a block of rows at a time while the frame is
// written (io::Field::fill_rows): no full-size copy of it on the device or
// the host. gather(first_id, count, block) fills the block's first count rows.
template <class Gather>
io::Field deferred_real_field(const char* name, const char* unit, int components, const SharedRows& rows, Gather gather)
{
  io::Field field{name, unit, components, {}, {}, {}};
  field.rows = rows->row.extent(0);
  field.integer = false;
  field.fill_rows = [rows, components, gather](std::size_t first_id, std::size_t count, io::Field& out) {
    const bool scalar = components == 1;
    const View<Real**>& block = scalar ? rows->scalars : rows->vectors;
    gather(first_id, count, block);
    const auto& host = scalar ? rows->scalars_host : rows->vectors_host;
    Kokkos::deep_copy(host, block);
    const auto width = static_cast<std::size_t>(components);
    out.values.resize(count * width);
    for (std::size_t k = 0; k < count; ++k)
      for (std::size_t c = 0; c < width; ++c) out.values[width * k + c] = host(k, c);
  };
  return field;
}

// Columns first .. first + components − 1 of a state field.
io::Field deferred_field(const char* name, const char* unit, const View<const Real**>& device, const SharedRows& rows, int first = 0,
                         int components = 3)
{
  return deferred_real_field(name, unit, components, rows, [device, rows, first](std::size_t first_id, std::size_t count, const View<Real**>& block) {
    gather_rows(device, first, rows->row, first_id, count, block);
  });
}

io::Field deferred_field(const char* name, const char* unit, const View<int*>& device, const SharedRows& rows)
{
  io::Field field{name, unit, 1, {}, {}, {}};
  field.rows = rows->row.extent(0);
  field.integer = true;
  field.fill_rows = [device, rows](std::size_t first_id, std::size_t count, io::Field& out) {
    gather_rows(device, rows->row, first_id, count, rows->integers);
    const auto& host = rows->integers_host;
    Kokkos::deep_copy(host, rows->integers);
    out.integers.resize(count);
    for (std::size_t k = 0; k < count; ++k) out.integers[k] = host(k);
  };
  return field;
}

}  // namespace

io::PointSet particle_snapshot(const ParticleState& state)
{
  const SharedRows rows = frame_rows(state);
  io::PointSet points;
  points.name = "particles";
  points.deferred_positions = deferred_field("position", "m", state.position, rows);
  points.point_fields.push_back(deferred_field("velocity", "m/s", state.velocity, rows));
  points.point_fields.push_back(deferred_field("angular_velocity", "rad/s", state.angular_velocity, rows));
  points.point_fields.push_back(deferred_field("force", "N", state.force, rows));
  points.point_fields.push_back(deferred_field("radius", "m", state.position, rows, 3, 1));
  points.point_fields.push_back(deferred_real_field(
      "mass", "kg", 1, rows, [state, rows](std::size_t first_id, std::size_t count, const View<Real**>& block) {
        gather_masses(state, rows->row, first_id, count, block);
      }));
  points.point_fields.push_back(deferred_field("id", "-", state.id, rows));
  points.point_fields.push_back(deferred_field("material", "-", state.material, rows));
  return points;
}

int particle_id_at(const ParticleState& state, int index)
{
  int id = -1;
  Kokkos::deep_copy(id, Kokkos::subview(state.id, index));
  return id;
}

}  // namespace millsim::coupling
