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
  auto id = Kokkos::create_mirror_view(state.id);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = initial.radius[i];
    const double m = initial.density[i] * 4.0 / 3.0 * M_PI * r * r * r;
    for (int d = 0; d < 3; ++d) {
      position(i, d) = initial.position[i][d];
      velocity(i, d) = initial.velocity[i][d];
    }
    radius(i) = r;
    mass(i) = m;
    inertia(i) = 0.4 * m * r * r;
    material(i) = initial.material[i];
    id(i) = static_cast<int>(i);
  }
  Kokkos::deep_copy(state.position, position);
  Kokkos::deep_copy(state.velocity, velocity);
  Kokkos::deep_copy(state.radius, radius);
  Kokkos::deep_copy(state.mass, mass);
  Kokkos::deep_copy(state.inertia, inertia);
  Kokkos::deep_copy(state.material, material);
  Kokkos::deep_copy(state.id, id);
  Kokkos::fence();
  return state;
}

namespace {
template <class ViewType>
std::vector<double> vector_field(const ViewType& device)
{
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), device);
  std::vector<double> values(host.extent(0) * 3);
  for (std::size_t i = 0; i < host.extent(0); ++i)
    for (int d = 0; d < 3; ++d) values[3 * i + d] = host(i, d);
  return values;
}
template <class ViewType, class T>
std::vector<T> scalar_field(const ViewType& device)
{
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), device);
  return std::vector<T>(host.data(), host.data() + host.extent(0));
}
}  // namespace

io::PointSet particle_snapshot(const ParticleState& state)
{
  io::PointSet points;
  points.name = "particles";
  points.positions = vector_field(state.position);
  points.point_fields.push_back({"velocity", "m/s", 3, vector_field(state.velocity), {}});
  points.point_fields.push_back({"angular_velocity", "rad/s", 3, vector_field(state.angular_velocity), {}});
  points.point_fields.push_back({"radius", "m", 1, scalar_field<decltype(state.radius), double>(state.radius), {}});
  points.point_fields.push_back({"mass", "kg", 1, scalar_field<decltype(state.mass), double>(state.mass), {}});
  points.point_fields.push_back({"id", "-", 1, {}, scalar_field<decltype(state.id), std::int32_t>(state.id)});
  points.point_fields.push_back({"material", "-", 1, {}, scalar_field<decltype(state.material), std::int32_t>(state.material)});
  return points;
}

int particle_id_at(const ParticleState& state, int index)
{
  int id = -1;
  Kokkos::deep_copy(id, Kokkos::subview(state.id, index));
  return id;
}

}  // namespace millsim::coupling
