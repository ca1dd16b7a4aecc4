#include "particle_transfer.hpp"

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
  auto inertia = Kokkos::create_mirror_view(state.inertia);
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
    inertia(i) = 0.4 * m * r * r;
    material(i) = initial.material[i];
    stiffness(i) = initial.stiffness_factor.empty() ? 0.0 : initial.stiffness_factor[i];
    id(i) = static_cast<int>(i);
  }
  Kokkos::deep_copy(state.position, position);
  Kokkos::deep_copy(state.velocity, velocity);
  Kokkos::deep_copy(state.angular_velocity, spin);
  Kokkos::deep_copy(state.mass, mass);
  Kokkos::deep_copy(state.inertia, inertia);
  Kokkos::deep_copy(state.material, material);
  Kokkos::deep_copy(state.stiffness_factor, stiffness);
  Kokkos::deep_copy(state.id, id);
  Kokkos::fence();
  return state;
}

namespace {

// Row of each id: the inverse of the device order.
std::vector<std::size_t> rows_by_id(const ParticleState& state)
{
  auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), state.id);
  std::vector<std::size_t> row(id.extent(0));
  for (std::size_t i = 0; i < row.size(); ++i) row[static_cast<std::size_t>(id(i))] = i;
  return row;
}

using Rows = std::shared_ptr<const std::vector<std::size_t>>;

// Columns first .. first + width − 1 of a device view, in id order, on the host.
template <class T, class ViewType>
std::vector<T> gather(const ViewType& device, const std::vector<std::size_t>& row, std::size_t first, std::size_t width)
{
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), device);
  std::vector<T> values(row.size() * width);
  for (std::size_t k = 0; k < row.size(); ++k) {
    if constexpr (ViewType::rank == 1)
      values[k] = static_cast<T>(host(row[k]));
    else
      for (std::size_t d = 0; d < width; ++d) values[width * k + d] = static_cast<T>(host(row[k], first + d));
  }
  return values;
}

// Columns first .. first + components − 1 of a field, gathered only when it
// is written (io::Field::fill).
template <class ViewType>
io::Field deferred_field(const char* name, const char* unit, const ViewType& device, const Rows& rows, int first = 0,
                         int components = ViewType::rank == 1 ? 1 : 3)
{
  io::Field field{name, unit, components, {}, {}, {}};
  field.fill = [device, rows, first](io::Field& out) {
    const auto width = static_cast<std::size_t>(out.components);
    if constexpr (std::is_integral_v<typename ViewType::value_type>)
      out.integers = gather<std::int32_t>(device, *rows, static_cast<std::size_t>(first), width);
    else
      out.values = gather<double>(device, *rows, static_cast<std::size_t>(first), width);
  };
  return field;
}

}  // namespace

io::PointSet particle_snapshot(const ParticleState& state)
{
  const Rows rows = std::make_shared<const std::vector<std::size_t>>(rows_by_id(state));
  io::PointSet points;
  points.name = "particles";
  points.positions = gather<double>(state.position, *rows, 0, 3);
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
