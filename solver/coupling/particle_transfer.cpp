#include "particle_transfer.hpp"

#include "kernels/state_gather.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <type_traits>

namespace millsim::coupling {

ParticleState upload_particles(const InitialParticles& initial)
{
  const std::size_t n = initial.radius.size();
  ParticleState state(n);
  auto position = Kokkos::create_mirror_view(state.position);
  auto velocity = Kokkos::create_mirror_view(state.velocity);
  auto spin = Kokkos::create_mirror_view(state.angular_velocity);
  auto mass = Kokkos::create_mirror_view(state.mass);
  auto material = Kokkos::create_mirror_view(state.material);
  auto stiffness = Kokkos::create_mirror_view(state.stiffness_factor);
  auto id = Kokkos::create_mirror_view(state.id);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = initial.radius[i];
    const double m = initial.density[i] * 4.0 / 3.0 * M_PI * r * r * r;
    for (int d = 0; d < 3; ++d) {
      position(i, d) = initial.position[i][d];
      velocity(i, d) = initial.velocity[i][d];
      spin(i, d) = initial.angular_velocity.empty() ? 0.0 : initial.angular_velocity[i][d];
    }
    position(i, 3) = r;
    mass(i) = m;
    material(i) = initial.material[i];
    stiffness(i) = initial.stiffness_factor.empty() ? 0.0 : initial.stiffness_factor[i];
    id(i) = static_cast<int>(i);
  }
  Kokkos::deep_copy(state.position, position);
  Kokkos::deep_copy(state.velocity, velocity);
  Kokkos::deep_copy(state.angular_velocity, spin);
  Kokkos::deep_copy(state.mass, mass);
  Kokkos::deep_copy(state.material, material);
  Kokkos::deep_copy(state.stiffness_factor, stiffness);
  Kokkos::deep_copy(state.id, id);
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
  View<Real**>::HostMirror vectors_host, scalars_host;
  View<int*>::HostMirror integers_host;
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

// Columns first .. first + components − 1 of a field in id order, gathered a
// block of rows at a time while the frame is written (io::Field::fill_rows):
// no full-size copy of it on the device or the host.
template <class ViewType>
io::Field deferred_field(const char* name, const char* unit, const ViewType& device, const SharedRows& rows, int first = 0,
                         int components = ViewType::rank == 1 ? 1 : 3)
{
  io::Field field{name, unit, components, {}, {}, {}};
  field.rows = rows->row.extent(0);
  field.integer = std::is_integral_v<typename ViewType::value_type>;
  field.fill_rows = [device, rows, first, components](std::size_t first_id, std::size_t count, io::Field& out) {
    if constexpr (std::is_integral_v<typename ViewType::value_type>) {
      gather_rows(device, rows->row, first_id, count, rows->integers);
      const auto& host = rows->integers_host;
      Kokkos::deep_copy(host, rows->integers);
      out.integers.resize(count);
      for (std::size_t k = 0; k < count; ++k) out.integers[k] = host(k);
    } else {
      const bool scalar = components == 1;
      const View<Real**>& block = scalar ? rows->scalars : rows->vectors;
      if constexpr (ViewType::rank == 1)
        gather_rows(device, rows->row, first_id, count, block);
      else
        gather_rows(device, first, rows->row, first_id, count, block);
      const auto& host = scalar ? rows->scalars_host : rows->vectors_host;
      Kokkos::deep_copy(host, block);
      const auto width = static_cast<std::size_t>(components);
      out.values.resize(count * width);
      for (std::size_t k = 0; k < count; ++k)
        for (std::size_t c = 0; c < width; ++c) out.values[width * k + c] = host(k, c);
    }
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
  points.point_fields.push_back(deferred_field("mass", "kg", state.mass, rows));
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
