#include "mesh_parts.hpp"

#include "geometry/stl_file.hpp"
#include "kernels/laws/triangle_distance.hpp"
#include "kernels/mesh_contact.hpp"
#include "solver/errors.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>

namespace millsim::dem {

geometry::Hig5Dimensions hig5_dimensions(const scene::MillSettings& m)
{
  geometry::Hig5Dimensions d;
  d.base_centre = Eigen::Vector3d(m.base_center[0], m.base_center[1], m.base_center[2]);
  d.chamber_diameter = m.chamber_diameter;
  d.chamber_height = m.chamber_height;
  d.shaft_diameter = m.shaft_diameter;
  d.disc_diameter = m.disc_diameter;
  d.disc_thickness = m.disc_thickness;
  d.disc_count = m.disc_count;
  d.disc_spacing = m.disc_spacing;
  d.bottom_clearance = m.bottom_clearance;
  d.element_size = m.element_size;
  d.inlet_diameter = m.inlet_diameter;
  d.outlet_diameter = m.outlet_diameter;
  return d;
}

MeshParts build_mesh_parts(const scene::Scene& scene)
{
  MeshParts result;
  if (scene.mill) {
    const scene::MillSettings& m = *scene.mill;
    const geometry::Hig5Dimensions d = hig5_dimensions(m);
    // 1e7 triangles would take gigabytes (the host meshes, the mesh kernel's
    // rows and bins): more is a unit mistake, not a mill (the full HIG5 at
    // 1 cm has 18 528).
    const double triangles = geometry::hig5_triangle_bound(d);
    if (triangles > 1e7)
      throw InputError(scene.resolved.issue("mill.element_size", "expected at most 1e7 triangles on the mill's surfaces, not about " +
                                                                     scene::format_value(triangles) + " (check the units: m)"));
    geometry::Hig5Mill mill;
    try {
      mill = geometry::make_hig5_mill(d);
    } catch (const std::invalid_argument& e) {
      throw InputError(scene.resolved.issue("mill", e.what()));
    }
    scene::PartRotation still = m.agitator;
    still.speed_rpm = 0;
    result.parts.push_back({std::move(mill.casing), m.material, still});
    result.parts.push_back({std::move(mill.shaft), m.material, m.agitator});
    for (auto& disc : mill.discs) result.parts.push_back({std::move(disc), m.material, m.agitator});
    result.enclosed_volume = mill.enclosed_volume;
    result.chamber_volume = mill.chamber_volume;
    result.inlet_area = mill.inlet_area;
    result.outlet_area = mill.outlet_area;
  }
  for (const auto& w : scene.mesh_walls) {
    try {
      result.parts.push_back({geometry::read_stl(w.file, w.scale, w.name), w.material, w.rotation});
    } catch (const geometry::MeshFileError& e) {
      throw InputError(scene.resolved.issue("mesh_walls." + w.name + ".file", e.what()));
    }
  }
  // The mesh kernel keeps one torque per part in its reduction, for a fixed
  // number of parts (kernels/mesh_contact.hpp).
  if (result.parts.size() > static_cast<std::size_t>(max_mesh_parts))
    throw InputError(scene.resolved.issue(scene.mesh_walls.empty() ? "mill.disc_count" : "mesh_walls",
                                          "expected at most " + std::to_string(max_mesh_parts) + " mesh parts in all (the mill counts " +
                                              "casing, shaft and each disc), not " + std::to_string(result.parts.size())));
  return result;
}

MeshClearance::MeshClearance(const std::vector<MeshPart>& parts) : part_count_(static_cast<int>(parts.size()))
{
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const geometry::TriangleMesh& mesh = parts[p].mesh;
    // Closed: every edge, between vertices welded by position (1e-9 m), in
    // exactly two triangles.
    std::map<std::array<long long, 3>, int> ids;
    const auto id = [&ids](const Eigen::Vector3d& v) {
      return ids.emplace(std::array<long long, 3>{std::llround(v.x() * 1e9), std::llround(v.y() * 1e9), std::llround(v.z() * 1e9)},
                         static_cast<int>(ids.size()))
          .first->second;
    };
    std::map<std::pair<int, int>, int> edge_uses;
    for (const auto& t : mesh.triangles) {
      const int v[3] = {id(mesh.vertices[t[0]]), id(mesh.vertices[t[1]]), id(mesh.vertices[t[2]])};
      for (int k = 0; k < 3; ++k) ++edge_uses[{std::min(v[k], v[(k + 1) % 3]), std::max(v[k], v[(k + 1) % 3])}];
    }
    const bool closed = std::all_of(edge_uses.begin(), edge_uses.end(), [](const auto& e) { return e.second == 2; });
    // Normals out of the solid (a disc) enclose a positive volume; normals
    // into the media (a casing) a negative one: the media belong inside it.
    double volume = 0;
    for (const auto& t : mesh.triangles) volume += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]])) / 6;
    solid_.push_back(volume > 0);
    for (const auto& t : mesh.triangles) {
      const std::array<Eigen::Vector3d, 3> corners{mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
      Box box;
      for (int d = 0; d < 3; ++d) {
        box.lower[d] = std::min({corners[0][d], corners[1][d], corners[2][d]});
        box.upper[d] = std::max({corners[0][d], corners[1][d], corners[2][d]});
      }
      triangles_.push_back(corners);
      boxes_.push_back(box);
      closed_part_.push_back(closed ? static_cast<int>(p) : -1);
    }
    closed_.push_back(closed);
  }
}

bool MeshClearance::in_solid(const Eigen::Vector3d& x) const
{
  // A ray from x in a direction no generated surface is aligned with
  // crosses a closed part's surface an odd number of times when x is inside
  // (Möller–Trumbore intersection per triangle).
  const Eigen::Vector3d ray = Eigen::Vector3d(0.0123, 0.0071, 1.0).normalized();
  std::vector<int> crossings(static_cast<std::size_t>(part_count_), 0);
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    if (closed_part_[t] < 0) continue;
    // Only triangles above x whose box the nearly vertical ray can reach.
    const Box& b = boxes_[t];
    const double rise = b.upper[2] - x.z();
    if (rise < 0) continue;
    const double drift_x = std::abs(ray.x() / ray.z()) * rise + 1e-9, drift_y = std::abs(ray.y() / ray.z()) * rise + 1e-9;
    if (x.x() < b.lower[0] - drift_x || x.x() > b.upper[0] + drift_x || x.y() < b.lower[1] - drift_y || x.y() > b.upper[1] + drift_y) continue;
    const auto& c = triangles_[t];
    const Eigen::Vector3d e1 = c[1] - c[0], e2 = c[2] - c[0], p = ray.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-300) continue;
    const Eigen::Vector3d s = x - c[0];
    const double u = s.dot(p) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = ray.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    if (e2.dot(q) / det > 0) ++crossings[static_cast<std::size_t>(closed_part_[t])];
  }
  for (int p = 0; p < part_count_; ++p) {
    if (!closed_[static_cast<std::size_t>(p)]) continue;
    const bool inside = crossings[static_cast<std::size_t>(p)] % 2 == 1;
    if (inside == solid_[static_cast<std::size_t>(p)]) return true;  // in a solid, or outside an enclosure
  }
  return false;
}

bool MeshClearance::clear(const scene::Vector3& x, double r) const
{
  const Vec3 p{x[0], x[1], x[2]};
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    const Box& b = boxes_[t];
    bool near = true;
    for (int d = 0; d < 3 && near; ++d) near = x[d] > b.lower[d] - r && x[d] < b.upper[d] + r;
    if (!near) continue;
    const auto& c = triangles_[t];
    const Vec3 q = closest_point_on_triangle(p, {c[0].x(), c[0].y(), c[0].z()}, {c[1].x(), c[1].y(), c[1].z()}, {c[2].x(), c[2].y(), c[2].z()})
                       .point;
    const Vec3 d = p - q;
    if (dot(d, d) < r * r) return false;
  }
  return !in_solid(Eigen::Vector3d(x[0], x[1], x[2]));
}

}  // namespace millsim::dem
