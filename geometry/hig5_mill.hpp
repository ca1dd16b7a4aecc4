#pragma once
// The simplified HIG5 pilot mill (paper Sec. 3.4, Table 2; dimensions marked
// assumed in PARAMETERS.md): a vertical cylindrical casing with floor and
// lid, a central shaft, and nine discs of one diameter on it (the bottom one
// and eight agitator discs), evenly spaced. One mesh per part, so that each
// part's torque and wear are reported on their own.

#include "triangle_mesh.hpp"

#include <vector>

namespace millsim::geometry {

struct Hig5Dimensions {
  Eigen::Vector3d base_centre{0, 0, 0};  // m, centre of the floor; the axis is +z
  double chamber_diameter = 0.150;       // m (assumed)
  double chamber_height = 0.3508;        // m: 6.2 L enclosed with the diameter above
  double shaft_diameter = 0.040;         // m (assumed)
  double disc_diameter = 0.120;          // m (assumed)
  double disc_thickness = 0.010;         // m (assumed)
  int disc_count = 9;                    // the bottom disc and eight agitator discs
  double disc_spacing = 0.039;           // m, from one disc's bottom face to the next's (assumed)
  double bottom_clearance = 0.020;       // m, floor to the bottom disc's bottom face (assumed)
  double element_size = 0.01;            // m, largest triangle edge along the surfaces (about)
  // Circular inlet in the floor and outlet in the lid, centred halfway
  // between shaft and casing, on opposite sides (positions and size assumed).
  double inlet_diameter = 0.02;   // m
  double outlet_diameter = 0.02;  // m
  // m from the axis: the inlet at +x, the outlet at −x.
  double patch_centre() const { return 0.25 * (chamber_diameter + shaft_diameter); }
};

struct Hig5Mill {
  TriangleMesh casing;              // wall, floor and lid; static; `patch` marks the inlet and outlet triangles
  TriangleMesh shaft;               // rotates
  std::vector<TriangleMesh> discs;  // disc_1 (bottom) .. disc_N, closed solids; rotate
  double enclosed_volume;           // m³, inside the casing
  double chamber_volume;            // m³, enclosed minus shaft and discs: what media and fluid fill
  double inlet_area, outlet_area;   // m², of the triangles marked (≈ π·d²/4)
  std::size_t triangle_count() const;
};

// Throws std::invalid_argument naming the dimension when the parts do not fit
// (discs wider than the chamber, discs above the lid, shaft wider than a disc).
Hig5Mill make_hig5_mill(const Hig5Dimensions& d);

// At least as many triangles as make_hig5_mill(d) makes (2 per quad of every
// tube and ring), in floating point so that a mistaken element_size cannot
// overflow it: to refuse a mesh before it is built.
double hig5_triangle_bound(const Hig5Dimensions& d);

}  // namespace millsim::geometry
