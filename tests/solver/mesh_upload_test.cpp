// The rotation-invariant footprint of the mesh parts (kernels/mesh_contact.hpp,
// built by solver/coupling/mesh_upload): every point within the reach and
// the skin of a triangle of a part must name that part (a particle listed at
// a rebuild moves less than half the skin before the next), checked by
// brute force over every triangle; and the points far from every wall name
// none, which is what the footprint is for.

#include "solver/coupling/mesh_upload.hpp"

#include "geometry/box_mesh.hpp"
#include "geometry/hig5_mill.hpp"
#include "kernels/laws/triangle_distance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace millsim::coupling {
namespace {

struct Parts {
  geometry::Hig5Mill mill;
  geometry::TriangleMesh tilted;  // a box turning about an axis of its own
  std::vector<MeshPartInput> inputs;
};

// The HIG5 with its floor's centre off the origin (so the static casing's
// default axis is not the agitator's), two discs, and a loose box.
Parts hig5_parts()
{
  geometry::Hig5Dimensions d;
  d.base_centre = Eigen::Vector3d(0.02, -0.01, 0.05);
  d.chamber_height = 0.1;
  d.disc_count = 2;
  Parts p{geometry::make_hig5_mill(d), geometry::make_box_mesh("box", {0.2, 0.2, 0.05}, {0.23, 0.22, 0.09}), {}};
  const Vec3 base{d.base_centre.x(), d.base_centre.y(), d.base_centre.z()};
  p.inputs.push_back({&p.mill.casing, 0, 0, 1e5, {0, 0, 0}, {0, 0, 1}, false});
  p.inputs.push_back({&p.mill.shaft, 0, 0, 1e5, base, {0, 0, 1}, true});
  for (const auto& disc : p.mill.discs) p.inputs.push_back({&disc, 0, 0, 1e5, base, {0, 0, 1}, true});
  p.inputs.push_back({&p.tilted, 0, 0, 1e5, {0.2, 0.2, 0}, {1, 0, 0}, true});
  return p;
}

double distance_to(const geometry::TriangleMesh& mesh, const Vec3& x)
{
  double nearest = 1e300;
  for (const auto& t : mesh.triangles) {
    const auto corner = [&](int k) { return Vec3{mesh.vertices[t[k]].x(), mesh.vertices[t[k]].y(), mesh.vertices[t[k]].z()}; };
    const Vec3 d = x - closest_point_on_triangle(x, corner(0), corner(1), corner(2)).point;
    nearest = std::min(nearest, std::sqrt(dot(d, d)));
  }
  return nearest;
}

// Whether every point within reach + skin of a part is in the
// part's footprint, over random points, half of them drawn near a surface (a
// vertex moved by up to five times the reach) where the answer matters.
void expect_footprint_covers(const Parts& p, const RevolvedFootprint& f, Real reach, Real skin)
{
  const Real grown = reach + skin;
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(0, 1), jitter(-5 * reach, 5 * reach);
  long long near_count = 0;
  for (int n = 0; n < 6000; ++n) {
    Vec3 x;
    if (n % 2 == 0) {
      x = {-0.06 + 0.3 * unit(random), -0.09 + 0.32 * unit(random), 0.04 + 0.12 * unit(random)};
    } else {
      const auto& mesh = *p.inputs[static_cast<std::size_t>(n / 2) % p.inputs.size()].mesh;
      const Eigen::Vector3d& v = mesh.vertices[static_cast<std::size_t>(unit(random) * mesh.vertices.size()) % mesh.vertices.size()];
      x = {v.x() + jitter(random), v.y() + jitter(random), v.z() + jitter(random)};
    }
    const unsigned named = f.parts_near(x);
    for (std::size_t k = 0; k < p.inputs.size(); ++k) {
      if (distance_to(*p.inputs[k].mesh, x) < grown) {
        ++near_count;
        EXPECT_TRUE((named >> k) & 1u) << "part " << k << " at (" << x.x << ", " << x.y << ", " << x.z << "), skin " << skin;
      }
    }
  }
  EXPECT_GT(near_count, 1000);  // the draw reached the surfaces
}

TEST(RevolvedFootprint, EveryPointWithinTheReachAndTheSkinOfAPartNamesIt)
{
  const Parts p = hig5_parts();
  const Real reach = 0.0015;
  // A skin of three radii (skin_ratio 3), and the default 0.3.
  expect_footprint_covers(p, upload_mesh_walls(p.inputs, reach, 3 * reach, 0).footprint, reach, 3 * reach);
  const MeshWalls walls = upload_mesh_walls(p.inputs, reach, 0.3 * reach, 0);
  const RevolvedFootprint& f = walls.footprint;
  const unsigned box_bit = 1u << (p.inputs.size() - 1);
  EXPECT_EQ(f.loose_parts, box_bit);  // the box turns about its own axis; the static casing takes the agitator's
  expect_footprint_covers(p, f, reach, 0.3 * reach);

  // Far from every wall (between the discs' rims and the casing, halfway up
  // the gap between the discs, and above the lid's reach): no part but the loose box.
  const Eigen::Vector3d b = Eigen::Vector3d(0.02, -0.01, 0.05);
  for (const double angle : {0.0, 1.0, 2.0, 4.0}) {
    const Vec3 gap{b.x() + 0.0675 * std::cos(angle), b.y() + 0.0675 * std::sin(angle), b.z() + 0.05};
    EXPECT_EQ(f.parts_near(gap), box_bit) << angle;
  }
}

}  // namespace
}  // namespace millsim::coupling
