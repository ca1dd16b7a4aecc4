#pragma once
// The fluid nodes of a chamber that is a solid of revolution about +z: a
// cylindrical casing (floor at z = 0, lid at z = height) around a shaft
// with discs on it, as the simplified HIG5 (geometry/hig5_mill). Every wall
// of such a chamber maps onto itself as the agitator turns, so the fluid
// can be solved on fixed (Eulerian) nodes with the agitator's nodes held at
// its rigid velocity ω·ẑ × x: no mesh motion, no remeshing (issue 6's
// fluid-only mill; Taylor–Couette between the shaft and the casing).
//
// The nodes lie on rings about the axis at radial and axial levels about
// `spacing` apart, with levels on every wall (the shaft, each disc's faces
// and rim, the casing, floor and lid), and about `spacing` apart along each
// ring (every other ring turned by half a spacing, so that Delaunay meets
// no four cospherical nodes in a row).

#include "fractional_step.hpp"

#include <vector>

namespace millsim::pfem {

struct RevolvedDisc {
  double bottom = 0, top = 0;  // m, of its faces
  double radius = 0;           // m
};

struct RevolvedChamber {
  double casing_radius = 0;  // m
  double height = 0;         // m, floor to lid
  double shaft_radius = 0;   // m; the shaft runs from floor to lid
  std::vector<RevolvedDisc> discs;
  // Free-slip floor and lid instead of no-slip ones: no end effects (the
  // Taylor–Couette flow of infinitely long cylinders).
  bool slip_ends = false;
  // Circular patches as the HIG5's (geometry/hig5_mill): the inlet in the
  // floor centred at x = +patch_centre, the outlet in the lid at x =
  // −patch_centre (radius 0: none). Outlet nodes hold p = 0 with the
  // do-nothing condition (FractionalStep's outflow); inlet nodes are walls
  // whose velocity set_inflow prescribes.
  double patch_centre = 0, inlet_radius = 0, outlet_radius = 0;  // m
};

struct ChamberFluid {
  FluidNodes nodes;            // every node fixed; wall velocities zero until set_agitator_speed
  std::vector<char> agitator;  // per node: on the shaft or a disc (rotates)
  std::vector<char> casing;    // per node: on the casing, floor or lid (static), not an inlet or outlet node
  std::vector<char> inlet;     // per node: on the inlet patch
  double spacing = 0;          // m
};

// Throws std::invalid_argument naming the dimension that does not fit (a
// disc beyond the casing or the lid, a shaft wider than a disc, a spacing
// that is not positive).
ChamberFluid chamber_fluid(const RevolvedChamber& chamber, double spacing);

// The agitator's nodes held at ω·ẑ × x (rad/s about +z), their velocity too.
void set_agitator_speed(ChamberFluid& fluid, double omega);

// The inlet's nodes held at the upward plug velocity U whose P1 flux
// through the floor's faces of `mesh` is `rate` (m³/s); returns U (m/s).
// Throws std::invalid_argument when the mesh has no inlet face.
double set_inflow(ChamberFluid& fluid, const geometry::AlphaMesh& mesh, double rate);

}  // namespace millsim::pfem
