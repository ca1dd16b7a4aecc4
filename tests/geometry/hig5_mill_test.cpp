// The HIG5 generator against the closed forms of its solids: the enclosed
// volume π·R²·H (PARAMETERS.md: 6.2 L), the volume of the faceted casing from
// the divergence theorem (inscribed polygon: N/2·R²·sin(2π/N)·H), normals out
// of the solids (into the media), and the parts that must exist.

#include "geometry/hig5_mill.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>

namespace millsim::geometry {
namespace {

// ∮ x·n dA / 3 over a mesh: its enclosed volume, negative when the normals
// point inwards.
double signed_volume(const TriangleMesh& m)
{
  double v = 0;
  for (const auto& t : m.triangles) v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6;
  return v;
}

TEST(Hig5Mill, DefaultEnclosesThePapersVolume)
{
  const Hig5Mill mill = make_hig5_mill({});
  EXPECT_NEAR(mill.enclosed_volume, 6.2e-3, 0.001 * 6.2e-3);  // 0.3508 m rounds the height to 0.1 mm
  ASSERT_EQ(mill.discs.size(), 9u);
  EXPECT_EQ(mill.discs.front().name, "disc_1");
  EXPECT_EQ(mill.casing.name, "casing");
  EXPECT_EQ(mill.shaft.name, "shaft");
  // Chamber = enclosed − shaft − nine disc annuli, by hand.
  const double shaft = M_PI * 0.02 * 0.02 * (0.3508 - 0.02), discs = 9 * M_PI * (0.06 * 0.06 - 0.02 * 0.02) * 0.01;
  EXPECT_NEAR(mill.chamber_volume, mill.enclosed_volume - shaft - discs, 1e-12);  // m³, round-off of litres (1e-3 m³)
  // The default mill has 18 528 triangles (docs/mill.md: casing 4 896, shaft
  // 3 264, nine discs of 1 152); 1000 only says the parts were meshed (the
  // count itself is checked against hig5_triangle_bound below).
  EXPECT_GT(mill.triangle_count(), 1000u);
}

TEST(Hig5Mill, CasingNormalsPointInwardAndEncloseThePolygonPrism)
{
  Hig5Dimensions d;
  const Hig5Mill mill = make_hig5_mill(d);
  const int n = static_cast<int>(std::ceil(2 * M_PI * 0.075 / d.element_size - 1e-9));
  const double prism = 0.5 * n * 0.075 * 0.075 * std::sin(2 * M_PI / n) * d.chamber_height;
  EXPECT_NEAR(signed_volume(mill.casing), -prism, 1e-9 * prism);  // closed, wound inwards: −V to round-off
}

TEST(Hig5Mill, DiscNormalsPointOutOfTheDisc)
{
  const Hig5Mill mill = make_hig5_mill({});
  for (const auto& disc : mill.discs) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& v : disc.vertices) centre += v;
    centre /= static_cast<double>(disc.vertices.size());
    for (const auto& t : disc.triangles) {
      const Eigen::Vector3d a = disc.vertices[t[0]], b = disc.vertices[t[1]], c = disc.vertices[t[2]];
      const Eigen::Vector3d normal = (b - a).cross(c - a), mid = (a + b + c) / 3;
      EXPECT_GT(normal.dot(mid - centre), 0) << disc.name;
    }
  }
}

TEST(Hig5Mill, InletAndOutletPatchesCoverTheirCircles)
{
  // The marked triangles (centroid inside the circle) approach π·d²/4 as the
  // mesh is refined: only the triangles the circle crosses are misjudged.
  // Bounds: 15% where the circle is two 10 mm elements across (the
  // default), 3% at 2 mm (ten across), and the finer mesh must be closer.
  Hig5Dimensions d;
  const double circle = M_PI * 0.01 * 0.01;
  const Hig5Mill coarse = make_hig5_mill(d);
  EXPECT_NEAR(coarse.inlet_area, circle, 0.15 * circle);
  d.element_size = 0.002;
  const Hig5Mill fine = make_hig5_mill(d);
  EXPECT_NEAR(fine.inlet_area, circle, 0.03 * circle);
  EXPECT_NEAR(fine.outlet_area, circle, 0.03 * circle);
  EXPECT_LT(std::abs(fine.inlet_area - circle), std::abs(coarse.inlet_area - circle));
  ASSERT_EQ(fine.casing.patch.size(), fine.casing.triangles.size());
  for (std::size_t t = 0; t < fine.casing.triangles.size(); ++t) {
    if (fine.casing.patch[t] == no_patch) continue;
    const Eigen::Vector3d centroid =
        (fine.casing.vertices[fine.casing.triangles[t][0]] + fine.casing.vertices[fine.casing.triangles[t][1]] +
         fine.casing.vertices[fine.casing.triangles[t][2]]) / 3;
    // Floor and lid: their vertices lie at z = 0 and z = H exactly, so the
    // centroid is off by about an ulp of H (6e-17 m); 1e-12 m is the
    // generator's own test for floor and lid, and a side-wall triangle's
    // centroid is a third of a 2 mm ring or more away.
    EXPECT_NEAR(centroid.z(), fine.casing.patch[t] == inlet_patch ? 0.0 : d.chamber_height, 1e-12);
  }
}

TEST(Hig5Mill, RefusesPartsThatDoNotFit)
{
  Hig5Dimensions d;
  d.disc_diameter = 0.16;
  EXPECT_THROW(make_hig5_mill(d), std::invalid_argument);
  d = {};
  d.disc_spacing = 0.05;  // nine discs reach above the lid
  EXPECT_THROW(make_hig5_mill(d), std::invalid_argument);
}

// The bound that refuses a mesh before it is built (scene validation) must
// never be below what the generator makes, and it should be close (each
// ring's centre fan makes one triangle per segment where the bound counts
// two: 10% of a 2 cm mesh, less the finer it is; a quarter is the bound on
// "close" that still tells a count of the wrong parts).
TEST(Hig5Mill, TriangleBoundIsAtLeastTheCountAndClose)
{
  for (const double size : {0.02, 0.01, 0.005, 0.0025}) {
    Hig5Dimensions d;
    d.element_size = size;
    const double made = static_cast<double>(make_hig5_mill(d).triangle_count());
    EXPECT_GE(hig5_triangle_bound(d), made) << size;
    EXPECT_LT(hig5_triangle_bound(d), 1.25 * made) << size;
  }
}

}  // namespace
}  // namespace millsim::geometry
