#include "hig5_mill.hpp"

#include "revolved_shapes.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <stdexcept>
#include <string>

namespace millsim::geometry {

namespace {

int divisions(double length, double element_size) { return std::max(1, static_cast<int>(std::ceil(length / element_size - 1e-9))); }

}  // namespace

std::size_t Hig5Mill::triangle_count() const
{
  std::size_t n = casing.triangles.size() + shaft.triangles.size();
  for (const auto& d : discs) n += d.triangles.size();
  return n;
}

double hig5_triangle_bound(const Hig5Dimensions& d)
{
  const auto parts = [&](double length) { return std::max(1.0, std::ceil(length / d.element_size)); };
  const double R = 0.5 * d.chamber_diameter, r_disc = 0.5 * d.disc_diameter;
  const double around = std::max(12.0, parts(2 * M_PI * R));
  const double casing = parts(d.chamber_height) + 2 * parts(R);
  const double shaft = parts(d.chamber_height - d.bottom_clearance);
  const double discs = d.disc_count * (2 * parts(r_disc) + parts(d.disc_thickness));
  return 2 * around * (casing + shaft + discs);
}

Hig5Mill make_hig5_mill(const Hig5Dimensions& d)
{
  const double R = 0.5 * d.chamber_diameter, r_shaft = 0.5 * d.shaft_diameter, r_disc = 0.5 * d.disc_diameter;
  const double top_disc_top = d.bottom_clearance + (d.disc_count - 1) * d.disc_spacing + d.disc_thickness;
  if (!(r_disc < R)) throw std::invalid_argument("disc_diameter must be below chamber_diameter");
  if (!(r_shaft < r_disc)) throw std::invalid_argument("shaft_diameter must be below disc_diameter");
  if (d.disc_count < 1) throw std::invalid_argument("disc_count must be at least 1");
  if (!(d.disc_thickness < d.disc_spacing) && d.disc_count > 1) throw std::invalid_argument("disc_thickness must be below disc_spacing");
  if (!(top_disc_top < d.chamber_height))
    throw std::invalid_argument("the top disc (at " + std::to_string(top_disc_top) + " m) must end below chamber_height");
  if (!(d.bottom_clearance > 0)) throw std::invalid_argument("bottom_clearance must be positive");
  if (!(d.element_size > 0)) throw std::invalid_argument("element_size must be positive");

  const Revolution around{d.base_centre, std::max(12, divisions(2 * M_PI * R, d.element_size))};
  Hig5Mill mill;
  mill.casing.name = "casing";
  add_tube(mill.casing, around, R, 0, d.chamber_height, divisions(d.chamber_height, d.element_size), true);
  add_ring(mill.casing, around, 0, 0, R, divisions(R, d.element_size), true);
  add_ring(mill.casing, around, d.chamber_height, 0, R, divisions(R, d.element_size), false);

  // The shaft runs from the bottom disc's bottom face (which closes it) to the lid.
  mill.shaft.name = "shaft";
  add_tube(mill.shaft, around, r_shaft, d.bottom_clearance, d.chamber_height, divisions(d.chamber_height - d.bottom_clearance, d.element_size),
           false);

  // Each disc is a closed solid (full faces: the part inside the shaft is
  // out of the beads' reach), so that insertion can tell its inside.
  const int rings = divisions(r_disc, d.element_size);
  for (int k = 0; k < d.disc_count; ++k) {
    TriangleMesh disc;
    disc.name = "disc_" + std::to_string(k + 1);
    const double z0 = d.bottom_clearance + k * d.disc_spacing, z1 = z0 + d.disc_thickness;
    add_ring(disc, around, z0, 0, r_disc, rings, false);
    add_ring(disc, around, z1, 0, r_disc, rings, true);
    add_tube(disc, around, r_disc, z0, z1, divisions(d.disc_thickness, d.element_size), false);
    mill.discs.push_back(std::move(disc));
  }

  // Inlet and outlet: the floor and lid triangles whose centroids lie within
  // the patch circles (at x = ±(R + r_shaft)/2).
  const double patch_centre = d.patch_centre();
  mill.casing.patch.assign(mill.casing.triangles.size(), no_patch);
  mill.inlet_area = mill.outlet_area = 0;
  for (std::size_t t = 0; t < mill.casing.triangles.size(); ++t) {
    const auto& tri = mill.casing.triangles[t];
    const Eigen::Vector3d a = mill.casing.vertices[tri[0]], b = mill.casing.vertices[tri[1]], c = mill.casing.vertices[tri[2]];
    const Eigen::Vector3d centroid = (a + b + c) / 3 - d.base_centre;
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const bool floor = std::abs(centroid.z()) < 1e-12, lid = std::abs(centroid.z() - d.chamber_height) < 1e-12;
    if (floor && std::hypot(centroid.x() - patch_centre, centroid.y()) < 0.5 * d.inlet_diameter) {
      mill.casing.patch[t] = inlet_patch;
      mill.inlet_area += area;
    } else if (lid && std::hypot(centroid.x() + patch_centre, centroid.y()) < 0.5 * d.outlet_diameter) {
      mill.casing.patch[t] = outlet_patch;
      mill.outlet_area += area;
    }
  }

  mill.enclosed_volume = M_PI * R * R * d.chamber_height;
  const double shaft_volume = M_PI * r_shaft * r_shaft * (d.chamber_height - d.bottom_clearance);
  const double disc_volume = d.disc_count * M_PI * (r_disc * r_disc - r_shaft * r_shaft) * d.disc_thickness;
  mill.chamber_volume = mill.enclosed_volume - shaft_volume - disc_volume;
  return mill;
}

}  // namespace millsim::geometry
