#include "mesh_upload.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace millsim::coupling {

namespace {

// Vertex ids by position, so that triangles which repeat a vertex (as every
// STL file does) share it: coordinates rounded to 1e-9 m.
class VertexWelder {
public:
  int id(const Eigen::Vector3d& p)
  {
    const std::array<long long, 3> key{std::llround(p.x() * 1e9), std::llround(p.y() * 1e9), std::llround(p.z() * 1e9)};
    const auto [it, added] = ids_.emplace(key, next_);
    if (added) ++next_;
    return it->second;
  }
  int count() const { return next_; }
  void start_from(int next) { next_ = next; ids_.clear(); }

private:
  std::map<std::array<long long, 3>, int> ids_;
  int next_ = 0;
};

}  // namespace

MeshWalls upload_mesh_walls(const std::vector<MeshPartInput>& parts, Real reach, Real wear_coefficient)
{
  if (parts.size() > static_cast<std::size_t>(max_mesh_parts))
    throw std::invalid_argument(std::to_string(parts.size()) + " mesh parts: at most " + std::to_string(max_mesh_parts));
  std::size_t triangle_total = 0;
  for (const auto& part : parts) triangle_total += part.mesh->triangles.size();

  MeshWalls walls;
  walls.parts = View<MeshPart*>("millsim::mesh_parts", parts.size());
  walls.corners = View<Real* [12]>("millsim::mesh_corners", triangle_total);
  walls.topology = View<int* [7]>("millsim::mesh_topology", triangle_total);
  walls.area = View<Real*>("millsim::mesh_area", triangle_total);
  walls.wear_depth = View<Real*>("millsim::wear_depth", triangle_total);
  walls.wear_coefficient = wear_coefficient;
  auto host_parts = Kokkos::create_mirror_view(walls.parts);
  auto corners = Kokkos::create_mirror_view(walls.corners);
  auto topology = Kokkos::create_mirror_view(walls.topology);
  auto area = Kokkos::create_mirror_view(walls.area);

  VertexWelder welder;
  std::map<std::pair<int, int>, int> edge_ids;
  std::vector<int> bin_start{0};
  std::vector<int> bin_triangles;
  std::size_t t = 0;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const geometry::TriangleMesh& mesh = *parts[p].mesh;
    welder.start_from(welder.count());  // parts never share vertices
    const std::size_t first_triangle = t;
    Eigen::Vector3d lower = Eigen::Vector3d::Constant(1e300), upper = Eigen::Vector3d::Constant(-1e300);
    const Eigen::Vector3d axis_point{parts[p].axis_point.x, parts[p].axis_point.y, parts[p].axis_point.z};
    const Eigen::Vector3d axis{parts[p].axis.x, parts[p].axis.y, parts[p].axis.z};
    double axial_lower = 1e300, axial_upper = -1e300, radial = 0;
    for (const auto& tri : mesh.triangles) {
      const Eigen::Vector3d a = mesh.vertices.at(tri[0]), b = mesh.vertices.at(tri[1]), c = mesh.vertices.at(tri[2]);
      const double doubled_area = (b - a).cross(c - a).norm();
      if (!(doubled_area > 1e-18))
        throw std::invalid_argument("mesh '" + mesh.name + "': triangle " + std::to_string(t - first_triangle) + " has zero area");
      const Eigen::Vector3d corner[3] = {a, b, c};
      int vertex[3];
      for (int k = 0; k < 3; ++k) {
        for (int d = 0; d < 3; ++d) corners(t, 3 * k + d) = corner[k][d];
        vertex[k] = welder.id(corner[k]);
        lower = lower.cwiseMin(corner[k]);
        upper = upper.cwiseMax(corner[k]);
        // A triangle's points are convex combinations of its corners, so the
        // corners bound its axial range and its distance from the axis.
        const double axial = (corner[k] - axis_point).dot(axis);
        axial_lower = std::min(axial_lower, axial);
        axial_upper = std::max(axial_upper, axial);
        radial = std::max(radial, (corner[k] - axis_point - axial * axis).norm());
      }
      topology(t, 0) = static_cast<int>(p);
      for (int k = 0; k < 3; ++k) {
        const std::pair<int, int> edge{std::min(vertex[k], vertex[(k + 1) % 3]), std::max(vertex[k], vertex[(k + 1) % 3])};
        const auto [it, added] = edge_ids.emplace(edge, static_cast<int>(edge_ids.size()));
        topology(t, 1 + k) = it->second;
        topology(t, 4 + k) = vertex[k];
      }
      area(t) = 0.5 * doubled_area;
      const Eigen::Vector3d normal = (b - a).cross(c - a) / doubled_area;
      for (int d = 0; d < 3; ++d) corners(t, 9 + d) = normal[d];
      ++t;
    }

    // Bins over the bounding box grown by the reach; a triangle goes into
    // every bin whose centre is within reach + half a bin diagonal of it.
    MeshPart& part = host_parts(p);
    part.motion = PartMotion{parts[p].axis_point, parts[p].axis, 1, 0, 0};
    part.material = parts[p].material;
    part.stiffness_per_radius = parts[p].stiffness_per_radius;
    part.stiffness_constant = parts[p].stiffness_constant;
    part.axial_lower = axial_lower - reach;
    part.axial_upper = axial_upper + reach;
    part.radial_reach2 = (radial + reach) * (radial + reach);
    const Eigen::Vector3d extent = (upper - lower).array() + 2 * reach;
    part.bin_size = std::max(2 * reach, extent.maxCoeff() / 128);
    for (int d = 0; d < 3; ++d) {
      part.bin_lower[d] = lower[d] - reach;
      part.bins[d] = std::max(1, static_cast<int>(std::ceil(extent[d] / part.bin_size)));
    }
    part.first_bin = static_cast<int>(bin_start.size()) - 1;
    const Real half_diagonal = 0.5 * std::sqrt(3.0) * part.bin_size;
    std::vector<std::vector<int>> in_bin(static_cast<std::size_t>(part.bins[0]) * part.bins[1] * part.bins[2]);
    for (std::size_t k = first_triangle; k < t; ++k) {
      const Vec3 a{corners(k, 0), corners(k, 1), corners(k, 2)}, b{corners(k, 3), corners(k, 4), corners(k, 5)},
          c{corners(k, 6), corners(k, 7), corners(k, 8)};
      int first[3], last[3];  // bins overlapping the triangle's box grown by the reach
      for (int d = 0; d < 3; ++d) {
        const double lo = std::min({corners(k, d), corners(k, 3 + d), corners(k, 6 + d)}) - reach;
        const double hi = std::max({corners(k, d), corners(k, 3 + d), corners(k, 6 + d)}) + reach;
        first[d] = std::clamp(static_cast<int>(std::floor((lo - part.bin_lower[d]) / part.bin_size)), 0, part.bins[d] - 1);
        last[d] = std::clamp(static_cast<int>(std::floor((hi - part.bin_lower[d]) / part.bin_size)), 0, part.bins[d] - 1);
      }
      for (int z = first[2]; z <= last[2]; ++z)
        for (int y = first[1]; y <= last[1]; ++y)
          for (int x = first[0]; x <= last[0]; ++x) {
            const Vec3 centre{part.bin_lower[0] + (x + 0.5) * part.bin_size, part.bin_lower[1] + (y + 0.5) * part.bin_size,
                              part.bin_lower[2] + (z + 0.5) * part.bin_size};
            const Vec3 d = centre - closest_point_on_triangle(centre, a, b, c).point;
            if (dot(d, d) < (reach + half_diagonal) * (reach + half_diagonal))
              in_bin[x + part.bins[0] * (y + static_cast<std::size_t>(part.bins[1]) * z)].push_back(static_cast<int>(k));
          }
    }
    for (const auto& list : in_bin) {
      bin_triangles.insert(bin_triangles.end(), list.begin(), list.end());
      bin_start.push_back(static_cast<int>(bin_triangles.size()));
    }
  }
  walls.vertex_count = welder.count();
  walls.edge_count = static_cast<int>(edge_ids.size());

  walls.bin_start = View<int*>("millsim::mesh_bin_start", bin_start.size());
  walls.bin_triangles = View<int*>("millsim::mesh_bin_triangles", bin_triangles.size());
  auto host_start = Kokkos::create_mirror_view(walls.bin_start);
  auto host_triangles = Kokkos::create_mirror_view(walls.bin_triangles);
  std::copy(bin_start.begin(), bin_start.end(), host_start.data());
  std::copy(bin_triangles.begin(), bin_triangles.end(), host_triangles.data());
  Kokkos::deep_copy(walls.bin_start, host_start);
  Kokkos::deep_copy(walls.bin_triangles, host_triangles);
  Kokkos::deep_copy(walls.parts, host_parts);
  Kokkos::deep_copy(walls.corners, corners);
  Kokkos::deep_copy(walls.topology, topology);
  Kokkos::deep_copy(walls.area, area);
  Kokkos::fence();
  return walls;
}

void set_part_motion(MeshWalls& walls, HostParts& host, const std::vector<double>& angle, const std::vector<double>& angular_velocity)
{
  if (host.extent(0) != walls.parts.extent(0)) {
    host = Kokkos::create_mirror_view(walls.parts);
    Kokkos::deep_copy(host, walls.parts);
  }
  for (std::size_t p = 0; p < host.extent(0); ++p) {
    host(p).motion.cos_angle = std::cos(angle.at(p));
    host(p).motion.sin_angle = std::sin(angle.at(p));
    host(p).motion.angular_velocity = angular_velocity.at(p);
  }
  Kokkos::deep_copy(walls.parts, host);
}

std::vector<double> download_wear(const MeshWalls& walls)
{
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), walls.wear_depth);
  return std::vector<double>(host.data(), host.data() + host.extent(0));
}

}  // namespace millsim::coupling
