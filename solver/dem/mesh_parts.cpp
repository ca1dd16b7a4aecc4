#include "mesh_parts.hpp"

#include "geometry/hig5_mill.hpp"
#include "geometry/stl_file.hpp"
#include "kernels/laws/triangle_distance.hpp"
#include "solver/errors.hpp"

#include <algorithm>

namespace millsim::dem {

MeshParts build_mesh_parts(const scene::Scene& scene)
{
  MeshParts result;
  if (scene.mill) {
    const scene::MillSettings& m = *scene.mill;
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
    geometry::Hig5Mill mill;
    try {
      mill = geometry::make_hig5_mill(d);
    } catch (const std::invalid_argument& e) {
      throw InputError(InputIssue{scene.resolved.file, 0, "mill", "", e.what()});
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
      throw InputError(InputIssue{scene.resolved.file, 0, "mesh_walls." + w.name + ".file", w.file, e.what()});
    }
  }
  return result;
}

MeshClearance::MeshClearance(const std::vector<MeshPart>& parts)
{
  for (const auto& part : parts)
    for (const auto& t : part.mesh.triangles) {
      const std::array<Eigen::Vector3d, 3> corners{part.mesh.vertices[t[0]], part.mesh.vertices[t[1]], part.mesh.vertices[t[2]]};
      Box box;
      for (int d = 0; d < 3; ++d) {
        box.lower[d] = std::min({corners[0][d], corners[1][d], corners[2][d]});
        box.upper[d] = std::max({corners[0][d], corners[1][d], corners[2][d]});
      }
      triangles_.push_back(corners);
      boxes_.push_back(box);
    }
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
  return true;
}

}  // namespace millsim::dem
