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

// The shared axis: the first turning part's, or the first part's when none
// turns. A part joins the footprint when it stands still (any axis serves it)
// or turns about that same line (to 1e-9 rad and m, the vertices' welding
// tolerance).
bool on_axis(const MeshPartInput& part, const Vec3& point, const Vec3& axis)
{
  if (!part.turns) return true;
  const Vec3 apart = part.axis_point - point;
  const Vec3 across = apart - dot(apart, axis) * axis;
  const Vec3 skew = cross(part.axis, axis);
  return dot(skew, skew) < 1e-18 && dot(across, across) < 1e-18;
}

// Least distance from the axis of a triangle whose corners, less their axial
// parts, are q0, q1, q2: the distance from the origin of the plane across
// the axis to the triangle projected onto it (a segment, if the triangle
// contains the axis's direction): 0 if it encloses the origin, else the
// nearest of its edges.
Real least_distance_from_axis(const Vec3& q0, const Vec3& q1, const Vec3& q2)
{
  const Vec3 q[3] = {q0, q1, q2};
  const Vec3 normal = cross(q1 - q0, q2 - q0);
  bool encloses = dot(normal, normal) > 0;
  Real least2 = 1e300;
  for (int k = 0; k < 3; ++k) {
    const Vec3 &a = q[k], &b = q[(k + 1) % 3];
    encloses = encloses && dot(cross(a, b), normal) >= 0;
    const Vec3 edge = b - a;
    const Real length2 = dot(edge, edge);
    const Real t = length2 > 0 ? std::clamp(-dot(a, edge) / length2, Real(0), Real(1)) : Real(0);
    const Vec3 nearest = a + t * edge;
    least2 = std::min(least2, dot(nearest, nearest));
  }
  return encloses ? Real(0) : std::sqrt(least2);
}

// RevolvedFootprint of the parts on the shared axis (mesh_contact.hpp). A
// triangle's points lie within its corners' axial range, at most its
// corners' largest distance from the axis (the distance from a line is
// convex) and at least least_distance_from_axis; both ranges grown by the
// reach, where a sphere of that radius can touch it (the distance from a
// line changes no faster than the point moves), and by the skin beyond it:
// a particle out of the footprint at a rebuild of the contact search cannot
// reach a part before the next one (it moves less than half the skin), so
// MeshContacts lists only those in it. (Grown by twice the reach where the
// skin was smaller, as before the twenty-fifth session, it listed 1.7 times
// as many beads of the full-size HIG5: docs/performance.md.)
RevolvedFootprint revolved_footprint(const std::vector<MeshPartInput>& parts, const std::vector<std::size_t>& first_triangle,
                                     const View<Real* [12]>::host_mirror_type& corners, Real reach, Real skin)
{
  const Real grown = reach + skin;
  RevolvedFootprint f;
  std::size_t shared = 0;
  while (shared < parts.size() && !parts[shared].turns) ++shared;
  if (shared == parts.size()) shared = 0;
  f.axis_point = parts[shared].axis_point;
  f.axis = parts[shared].axis;

  struct Range {
    Real axial_lower, axial_upper, radial_lower, radial_upper;
  };
  std::vector<Range> ranges;  // per triangle of the parts on the axis
  std::vector<int> owner;
  Real axial_lower = 1e300, axial_upper = -1e300, radial_upper = 0;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    if (!on_axis(parts[p], f.axis_point, f.axis)) {
      f.loose_parts |= 1u << p;
      continue;
    }
    for (std::size_t t = first_triangle[p]; t < first_triangle[p + 1]; ++t) {
      Range r{1e300, -1e300, 0, 0};
      Vec3 across[3];
      for (int k = 0; k < 3; ++k) {
        const Vec3 from = Vec3{corners(t, 3 * k), corners(t, 3 * k + 1), corners(t, 3 * k + 2)} - f.axis_point;
        const Real axial = dot(from, f.axis);
        across[k] = from - axial * f.axis;
        r.axial_lower = std::min(r.axial_lower, axial);
        r.axial_upper = std::max(r.axial_upper, axial);
        r.radial_upper = std::max(r.radial_upper, norm(across[k]));
      }
      r.radial_lower = least_distance_from_axis(across[0], across[1], across[2]);
      r = {r.axial_lower - grown, r.axial_upper + grown, std::max(Real(0), r.radial_lower - grown), r.radial_upper + grown};
      axial_lower = std::min(axial_lower, r.axial_lower);
      axial_upper = std::max(axial_upper, r.axial_upper);
      radial_upper = std::max(radial_upper, r.radial_upper);
      ranges.push_back(r);
      owner.push_back(static_cast<int>(p));
    }
  }
  if (ranges.empty()) {
    f.cells = View<unsigned*>("millsim::mesh_footprint", 1);  // no cells: only the loose parts are near
    return f;
  }
  // Cells of about the reach along the axis and, at the outermost radius,
  // across it (the squared distance is uniform in the cells: finer outward);
  // at most some 4e6 of them.
  Real cell = reach;
  while ((axial_upper - axial_lower) / cell * (radial_upper / cell) > 4e6) cell *= 2;
  f.axial_lower = axial_lower;
  f.axial_cells = std::max(1, static_cast<int>(std::ceil((axial_upper - axial_lower) / cell)));
  f.radial_cells = std::max(1, static_cast<int>(std::ceil(radial_upper / cell)));
  f.axial_cell_inverse = f.axial_cells / (axial_upper - axial_lower);
  f.radial2_cell_inverse = f.radial_cells / (radial_upper * radial_upper);
  f.cells = View<unsigned*>("millsim::mesh_footprint", static_cast<std::size_t>(f.axial_cells) * f.radial_cells);
  auto cells = Kokkos::create_mirror_view(f.cells);
  Kokkos::deep_copy(cells, 0u);
  const auto index = [](Real at, int count) { return std::clamp(static_cast<int>(std::floor(at)), 0, count - 1); };
  for (std::size_t k = 0; k < ranges.size(); ++k) {
    const Range& r = ranges[k];
    const int a0 = index((r.axial_lower - f.axial_lower) * f.axial_cell_inverse, f.axial_cells);
    const int a1 = index((r.axial_upper - f.axial_lower) * f.axial_cell_inverse, f.axial_cells);
    const int b0 = index(r.radial_lower * r.radial_lower * f.radial2_cell_inverse, f.radial_cells);
    const int b1 = index(r.radial_upper * r.radial_upper * f.radial2_cell_inverse, f.radial_cells);
    for (int b = b0; b <= b1; ++b)
      for (int a = a0; a <= a1; ++a) cells(a + f.axial_cells * b) |= 1u << owner[k];
  }
  Kokkos::deep_copy(f.cells, cells);
  return f;
}

}  // namespace

MeshWalls upload_mesh_walls(const std::vector<MeshPartInput>& parts, Real reach, Real skin, Real wear_coefficient)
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
  if (wear_coefficient > 0) walls.wear_added = Kokkos::Experimental::create_scatter_view(walls.wear_depth);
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
  std::vector<std::size_t> first_triangles;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const geometry::TriangleMesh& mesh = *parts[p].mesh;
    welder.start_from(welder.count());  // parts never share vertices
    const std::size_t first_triangle = t;
    first_triangles.push_back(t);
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
    const Real bin_size = std::max(2 * reach, extent.maxCoeff() / 128);
    part.bin_size_inverse = 1 / bin_size;
    for (int d = 0; d < 3; ++d) {
      part.bin_lower[d] = lower[d] - reach;
      part.bins[d] = std::max(1, static_cast<int>(std::ceil(extent[d] / bin_size)));
    }
    part.first_bin = static_cast<int>(bin_start.size()) - 1;
    const Real half_diagonal = 0.5 * std::sqrt(3.0) * bin_size;
    std::vector<std::vector<int>> in_bin(static_cast<std::size_t>(part.bins[0]) * part.bins[1] * part.bins[2]);
    for (std::size_t k = first_triangle; k < t; ++k) {
      const Vec3 a{corners(k, 0), corners(k, 1), corners(k, 2)}, b{corners(k, 3), corners(k, 4), corners(k, 5)},
          c{corners(k, 6), corners(k, 7), corners(k, 8)};
      int first[3], last[3];  // bins overlapping the triangle's box grown by the reach
      for (int d = 0; d < 3; ++d) {
        const double lo = std::min({corners(k, d), corners(k, 3 + d), corners(k, 6 + d)}) - reach;
        const double hi = std::max({corners(k, d), corners(k, 3 + d), corners(k, 6 + d)}) + reach;
        first[d] = std::clamp(static_cast<int>(std::floor((lo - part.bin_lower[d]) / bin_size)), 0, part.bins[d] - 1);
        last[d] = std::clamp(static_cast<int>(std::floor((hi - part.bin_lower[d]) / bin_size)), 0, part.bins[d] - 1);
      }
      for (int z = first[2]; z <= last[2]; ++z)
        for (int y = first[1]; y <= last[1]; ++y)
          for (int x = first[0]; x <= last[0]; ++x) {
            const Vec3 centre{part.bin_lower[0] + (x + 0.5) * bin_size, part.bin_lower[1] + (y + 0.5) * bin_size,
                              part.bin_lower[2] + (z + 0.5) * bin_size};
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
  first_triangles.push_back(t);
  walls.footprint = revolved_footprint(parts, first_triangles, corners, reach, skin);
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
