#include "particle_transfer.hpp"

#include <cmath>

namespace millsim::coupling {

ParticleState upload_particles(const InitialParticles& initial)
{
  const std::size_t n = initial.radius.size();
  ParticleState state(n);
  auto position = Kokkos::create_mirror_view(state.position);
  auto velocity = Kokkos::create_mirror_view(state.velocity);
  auto radius = Kokkos::create_mirror_view(state.radius);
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
    }
    position(i, 3) = r;
    radius(i) = r;
    mass(i) = m;
    inertia(i) = 0.4 * m * r * r;
    material(i) = initial.material[i];
    stiffness(i) = initial.stiffness_factor.empty() ? 0.0 : initial.stiffness_factor[i];
    id(i) = static_cast<int>(i);
  }
  Kokkos::deep_copy(state.position, position);
  Kokkos::deep_copy(state.velocity, velocity);
  Kokkos::deep_copy(state.radius, radius);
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

template <class ViewType>
std::vector<double> vector_field(const ViewType& device, const std::vector<std::size_t>& row)
{
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), device);
  std::vector<double> values(row.size() * 3);
  for (std::size_t k = 0; k < row.size(); ++k)
    for (int d = 0; d < 3; ++d) values[3 * k + d] = host(row[k], d);
  return values;
}

template <class T, class ViewType>
std::vector<T> scalar_field(const ViewType& device, const std::vector<std::size_t>& row)
{
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), device);
  std::vector<T> values(row.size());
  for (std::size_t k = 0; k < row.size(); ++k) values[k] = static_cast<T>(host(row[k]));
  return values;
}

}  // namespace

io::PointSet particle_snapshot(const ParticleState& state)
{
  const auto row = rows_by_id(state);
  io::PointSet points;
  points.name = "particles";
  points.positions = vector_field(state.position, row);
  points.point_fields.push_back({"velocity", "m/s", 3, vector_field(state.velocity, row), {}});
  points.point_fields.push_back({"angular_velocity", "rad/s", 3, vector_field(state.angular_velocity, row), {}});
  points.point_fields.push_back({"force", "N", 3, vector_field(state.force, row), {}});
  points.point_fields.push_back({"radius", "m", 1, scalar_field<double>(state.radius, row), {}});
  points.point_fields.push_back({"mass", "kg", 1, scalar_field<double>(state.mass, row), {}});
  points.point_fields.push_back({"id", "-", 1, {}, scalar_field<std::int32_t>(state.id, row)});
  points.point_fields.push_back({"material", "-", 1, {}, scalar_field<std::int32_t>(state.material, row)});
  return points;
}

int particle_id_at(const ParticleState& state, int index)
{
  int id = -1;
  Kokkos::deep_copy(id, Kokkos::subview(state.id, index));
  return id;
}

}  // namespace millsim::coupling
