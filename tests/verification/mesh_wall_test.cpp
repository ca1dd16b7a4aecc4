// Sphere–triangle-mesh contacts against the closed forms of the linear law
// (VALIDATION.md §1: t_c = π/(ω0·√(1 − ζ²)), e = exp(−πζ/√(1 − ζ²))) and
// against the analytic plane wall: impacts on a triangle's face, on edges and
// vertices shared by several triangles of a flat floor (one contact, not
// two or six), on a convex edge and a convex corner of a cube; an oblique
// sliding impact; and a bead held on a rotating disc, whose friction torque
// and Archard wear have closed forms (VALIDATION.md §8).

#include "geometry/box_mesh.hpp"
#include "geometry/revolved_shapes.hpp"
#include "impact.hpp"

#include <Eigen/Geometry>

#include <gtest/gtest.h>

namespace millsim::testing {
namespace {

constexpr double radius = 1e-3, density = 3900, stiffness = 1e5;

// Floor z = 0 over [-L, L]² as n × n squares, each cut along its diagonal:
// 6 triangles meet at an inner vertex.
geometry::TriangleMesh floor_mesh(double half_width, int n)
{
  geometry::TriangleMesh mesh;
  mesh.name = "floor";
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) mesh.vertices.emplace_back(-half_width + 2 * half_width * i / n, -half_width + 2 * half_width * j / n, 0);
  const auto at = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return mesh;
}

struct MeshImpact {
  double restitution;
  double contact_time;  // s, steps with a mesh contact × dt
  Vec3 velocity_after;
  Vec3 spin_after;
};

// A sphere sent along −normal at `speed` onto `target` (a point of the mesh
// whose contact normal is `normal`), starting 20 steps of flight away.
MeshImpact mesh_impact(const geometry::TriangleMesh& mesh, Vec3 target, Vec3 normal, double e, Vec3 tangential_velocity = {0, 0, 0},
                       double friction = 0)
{
  const double m = sphere_mass(radius, density), speed = 0.5;
  const double zeta = damping_ratio_for(e);
  const double t_c = M_PI / (std::sqrt(stiffness / m) * std::sqrt(1 - zeta * zeta));
  const double dt = t_c / 2000;
  const Vec3 start = target + (radius + 20 * speed * dt) * normal;
  const Vec3 velocity = tangential_velocity - speed * normal;
  DemHarness h(spheres({start}, {velocity}, radius, density), stiffness, {zeta, 2.0 / 7.0, 0.0, friction, 0.0}, {}, -0.05, 0.05);
  h.use_meshes({mesh}, stiffness);
  long long touching_steps = 0;
  for (int k = 0; k < 8000; ++k) {
    h.step(dt);
    touching_steps += h.last_meshes().contacts.wall_contacts > 0 ? 1 : 0;
    EXPECT_LE(h.last_meshes().contacts.wall_contacts, 1) << "one sphere, one contact: a feature was counted twice";
  }
  return {dot(h.velocities()[0], normal) / speed, touching_steps * dt, h.velocities()[0], h.angular_velocities()[0]};
}

double closed_form_contact_time(double e)
{
  const double zeta = damping_ratio_for(e);
  return M_PI / (std::sqrt(stiffness / sphere_mass(radius, density)) * std::sqrt(1 - zeta * zeta));
}

struct Target {
  const char* where;
  Vec3 point;
};

class FloorImpact : public ::testing::TestWithParam<std::tuple<double, int>> {};

TEST_P(FloorImpact, EqualsTheClosedFormOnFacesEdgesAndVertices)
{
  const auto [e, which] = GetParam();
  // Squares of 2 mm: smaller than the sphere, so several triangles lie within its reach.
  const geometry::TriangleMesh floor = floor_mesh(0.01, 10);
  const Target targets[] = {{"face", {0.0013, 0.0005, 0}},
                            {"diagonal edge", {0.0011, 0.0011, 0}},
                            {"grid-line edge", {0.0013, 0.002, 0}},
                            {"vertex of six triangles", {0.002, 0.002, 0}}};
  const Target& target = targets[which];
  const MeshImpact m = mesh_impact(floor, target.point, {0, 0, 1}, e);
  const double t_c = closed_form_contact_time(e);
  // The tolerances: 0.5% on e, 1% on t_c. The contact time is
  // counted in whole steps (1/2000 of t_c); a feature counted twice would
  // double the stiffness and shorten t_c by 29%.
  RecordProperty("restitution_relative_error", std::to_string((m.restitution - e) / e));
  RecordProperty("contact_time_relative_error", std::to_string((m.contact_time - t_c) / t_c));
  EXPECT_NEAR(m.restitution, e, 0.005 * e) << target.where;
  EXPECT_NEAR(m.contact_time, t_c, 0.01 * t_c) << target.where;
}

INSTANTIATE_TEST_SUITE_P(RestitutionSweep, FloorImpact,
                         ::testing::Combine(::testing::Values(0.1, 0.5, 0.9, 1.0), ::testing::Values(0, 1, 2, 3)));

TEST(MeshWall, ConvexEdgeAndCornerOfACubeGiveOneContactOfTheLinearLaw)
{
  // Cube [-5, 5]³ mm (two triangles per face); the normal at an edge or a
  // corner is the bisector, and the sphere feels one point contact there.
  const geometry::TriangleMesh cube = geometry::make_box_mesh("cube", {-0.005, -0.005, -0.005}, {0.005, 0.005, 0.005});
  const double e = 0.5;
  const double s2 = 1 / std::sqrt(2.0), s3 = 1 / std::sqrt(3.0);
  const MeshImpact edge = mesh_impact(cube, {0.005, 0.001, 0.005}, {s2, 0, s2}, e);
  const MeshImpact corner = mesh_impact(cube, {0.005, 0.005, 0.005}, {s3, s3, s3}, e);
  const double t_c = closed_form_contact_time(e);
  RecordProperty("errors_edge_corner", std::to_string((edge.restitution - e) / e) + " " + std::to_string((edge.contact_time - t_c) / t_c) +
                                           " " + std::to_string((corner.restitution - e) / e) + " " +
                                           std::to_string((corner.contact_time - t_c) / t_c));
  EXPECT_NEAR(edge.restitution, e, 0.005 * e);  // tolerances as above
  EXPECT_NEAR(edge.contact_time, t_c, 0.01 * t_c);
  EXPECT_NEAR(corner.restitution, e, 0.005 * e);
  EXPECT_NEAR(corner.contact_time, t_c, 0.01 * t_c);
}

TEST(MeshWall, ObliqueSlidingImpactEqualsTheAnalyticPlane)
{
  // Sliding regime (tangential speed 3× the normal one, μ = 0.1): rebound
  // velocity and spin against a plane wall z = 0 in the same harness.
  const double e = 0.8, mu = 0.1;
  const Vec3 tangential{1.5, 0.4, 0};
  const MeshImpact mesh = mesh_impact(floor_mesh(0.01, 10), {0.0011, 0.0011, 0}, {0, 0, 1}, e, tangential, mu);

  const double zeta = damping_ratio_for(e), dt = closed_form_contact_time(e) / 2000, speed = 0.5;
  const Vec3 start{0.0011, 0.0011, radius + 20 * speed * dt};
  DemHarness plane(spheres({start}, {tangential - Vec3{0, 0, speed}}, radius, density), stiffness, {zeta, 2.0 / 7.0, 0.0, mu, 0.0},
                   {plane_wall({0, 0, 0}, {0, 0, 1}, stiffness)}, -0.05, 0.05);
  for (int k = 0; k < 8000; ++k) plane.step(dt);
  const Vec3 v = plane.velocities()[0], w = plane.angular_velocities()[0];
  // The same law on the same plane: equal up to round-off in the closest
  // point (1e-9 relative is far below any physical tolerance).
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR((&mesh.velocity_after.x)[d], (&v.x)[d], 1e-9 * norm(v));
    EXPECT_NEAR((&mesh.spin_after.x)[d], (&w.x)[d], 1e-9 * norm(w));
  }
  // It did spin up: friction acted. The impact slides throughout (the
  // contact point's tangential speed falls by 3.5·μ·(1 + e)·v_n = 0.32 m/s
  // of its 1.55 m/s), so Δω = (5/2)·μ·(1 + e)·v_n/R = 225 rad/s; 100 only
  // tells friction from none (the value itself is the plane's, to 1e-9,
  // above).
  EXPECT_GT(norm(w), 100.0);
}

// A closed disc of radius 60 mm and thickness 10 mm, top face at z = 0, about
// the z axis: `segments` around, its faces in `rings` rings.
geometry::TriangleMesh disc_mesh(int segments, int rings)
{
  geometry::TriangleMesh disc;
  disc.name = "disc";
  const geometry::Revolution around{{0, 0, 0}, segments};
  geometry::add_ring(disc, around, 0, 0, 0.06, rings, true);
  geometry::add_ring(disc, around, -0.01, 0, 0.06, rings, false);
  geometry::add_tube(disc, around, 0.06, -0.01, 0, 1, false);
  return disc;
}

TEST(MeshWall, BeadHeldOnARotatingDiscGivesCoulombTorqueAndArchardWear)
{
  // A disc of radius 60 mm, top face at z = 0, turning at ω about z; a bead
  // held at ρ = 40 mm (its horizontal velocity and spin zeroed every step)
  // rests on it under gravity, so F_n = m·g and the disc slides under it at
  // ω·ρ. Closed forms: torque on the disc −μ·F_n·ρ; wear volume
  // (k/H)·F_n·ω·ρ·t (VALIDATION.md §8).
  const double omega = 10.0, rho = 0.04, mu = 0.5, k_over_h = 1e-12, g = 9.81;
  const geometry::TriangleMesh disc = disc_mesh(64, 6);

  const double m = sphere_mass(radius, density);
  const double dt = closed_form_contact_time(0.1) / 200;
  DemHarness h(spheres({{rho, 0, radius - m * g / stiffness}}, {{0, 0, 0}}, radius, density), stiffness,
               {damping_ratio_for(0.1), 2.0 / 7.0, 0.0, mu, 0.0}, {}, -0.1, 0.1);
  h.use_meshes({disc}, stiffness, {omega}, {0, 0, 0}, {0, 0, 1}, k_over_h);
  const auto hold = [&] {
    auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), h.state().velocity);
    auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), h.state().angular_velocity);
    v(0, 0) = v(0, 1) = 0;
    w(0, 0) = w(0, 1) = w(0, 2) = 0;
    Kokkos::deep_copy(h.state().velocity, v);
    Kokkos::deep_copy(h.state().angular_velocity, w);
  };
  const auto wear_volume = [&] {
    const auto depth = h.wear_depth();
    double volume = 0;
    for (std::size_t t = 0; t < depth.size(); ++t) {
      const auto& tri = disc.triangles[t];
      volume += depth[t] * 0.5 * (disc.vertices[tri[1]] - disc.vertices[tri[0]]).cross(disc.vertices[tri[2]] - disc.vertices[tri[0]]).norm();
    }
    return volume;
  };
  for (int k = 0; k < 2000; ++k) {  // settle: 10 contact times at ζ(e = 0.1)
    h.step(dt, {0, 0, -g});
    hold();
  }
  const double wear_before = wear_volume();
  double torque_sum = 0;
  const int steps = 4000;
  for (int k = 0; k < steps; ++k) {
    h.step(dt, {0, 0, -g});
    hold();
    torque_sum += h.last_meshes().torque[0];
  }
  const double F_n = m * g, duration = steps * dt;
  // 0.5%: the contact is settled (its normal oscillation decays by e per
  // contact time: 1e-10 after the settling), the sliding is steady, and the
  // friction is at its Coulomb limit every step; what remains is the
  // contact point's radius ρ to within the overlap (2.5e-7 relative).
  const double expected_wear = k_over_h * F_n * omega * rho * duration;
  RecordProperty("torque_and_wear_relative_errors", std::to_string((torque_sum / steps + mu * F_n * rho) / (mu * F_n * rho)) + " " +
                                                        std::to_string((wear_volume() - wear_before - expected_wear) / expected_wear));
  EXPECT_NEAR(torque_sum / steps, -mu * F_n * rho, 0.005 * mu * F_n * rho);
  EXPECT_NEAR(wear_volume() - wear_before, expected_wear, 0.005 * expected_wear);
  // Held in place: the friction acts along y (the disc slides under the
  // bead at ω·ρ in y), so x, the lever arm, moves by round-off only; 1e-9 m
  // is 2.5e-8 of ρ, far inside the torque's and the wear's 0.5%.
  EXPECT_NEAR(h.positions()[0].x, rho, 1e-9);
}

TEST(MeshWall, WearOfManyBeadsSlidingOnFewTrianglesIsTheSameToTheBitInEveryRun)
{
  // 1251 beads resting on a disc of 8 sectors that turns under them:
  // each step every sector gets the wear of about 150 contacts, from the
  // candidates of both threads. Summed by atomic adds, the order of those adds
  // (and so the last bits of the wear) would follow the threads' timing; the
  // wear must instead be the same to the bit in every run at a fixed thread
  // count, as the rest of the state is (docs/verification.md, Reproducibility).
  if (ExecutionSpace().concurrency() < 2) GTEST_SKIP() << "one thread: no order of threads to vary";
  const double omega = 10.0, mu = 0.5, k_over_h = 1e-12, g = 9.81;
  const geometry::TriangleMesh disc = disc_mesh(8, 1);

  const double m = sphere_mass(radius, density);
  std::vector<Vec3> x, v;
  for (double px = -0.05; px <= 0.05; px += 2.5 * radius)
    for (double py = -0.05; py <= 0.05; py += 2.5 * radius)
      if (px * px + py * py < 0.05 * 0.05) {
        x.push_back({px, py, radius - m * g / stiffness});
        v.push_back({0, 0, 0});
      }
  const double dt = closed_form_contact_time(0.1) / 200;
  const auto run = [&] {
    DemHarness h(spheres(x, v, radius, density), stiffness, {damping_ratio_for(0.1), 2.0 / 7.0, 0.0, mu, 0.0}, {}, -0.1, 0.1);
    h.use_meshes({disc}, stiffness, {omega}, {0, 0, 0}, {0, 0, 1}, k_over_h);
    for (int k = 0; k < 500; ++k) h.step(dt, {0, 0, -g});
    return h.wear_depth();
  };
  const std::vector<double> first = run();
  int worn = 0;
  for (double depth : first) worn += depth > 0 ? 1 : 0;
  ASSERT_GE(worn, 8) << "every sector of the top face carries beads";
  for (int repeat = 0; repeat < 5; ++repeat) {
    const std::vector<double> again = run();
    ASSERT_EQ(again.size(), first.size());
    for (std::size_t t = 0; t < first.size(); ++t) EXPECT_EQ(again[t], first[t]) << "triangle " << t << ", repeat " << repeat;
  }
}

}  // namespace
}  // namespace millsim::testing

namespace millsim::testing {
namespace {

// A bed of 300 beads settled in a cylinder: the analytic cylinder and floor
// against a 64-facet meshed tube and floor (VALIDATION: the same packed bed
// within statistics).
struct SettledBed {
  double centre_height;  // m, mean z of the beads
  double wall_contacts;  // at the end
};

SettledBed settle_in_cylinder(bool meshed, double shift)
{
  const double R = 0.008, r = 0.001, k = 2e3, e = 0.5;
  std::vector<Vec3> x, v;
  for (int layer = 0; x.size() < 300; ++layer)
    for (double px = -R; px <= R; px += 2.2 * r)
      for (double py = -R; py <= R; py += 2.2 * r)
        if (std::hypot(px, py) < R - 1.2 * r && x.size() < 300) {
          x.push_back({px + shift * r * (layer % 2), py, 1.2 * r + layer * 2.2 * r});
          v.push_back({0, 0, 0});
        }
  const MaterialPair pair{damping_ratio_for(e), 2.0 / 7.0, 0.0, 0.3, 0.01};
  std::vector<AnalyticWall> walls;
  if (!meshed) {
    AnalyticWall side{};
    side.shape = WallShape::cylinder;
    side.point = {0, 0, 0};
    side.direction = {0, 0, 1};
    side.radius = R;
    side.media_inside = 1;
    side.stiffness_constant = 2 * k;
    walls = {plane_wall({0, 0, 0}, {0, 0, 1}, k), side};
  }
  DemHarness h(spheres(x, v, r, density), k, pair, walls, -0.05, 0.05);
  if (meshed) {
    geometry::TriangleMesh pot;
    pot.name = "pot";
    const geometry::Revolution around{{0, 0, 0}, 64};
    // Facets inscribed in the circle would narrow it: the tube through the
    // facets' midpoints has the analytic radius.
    geometry::add_tube(pot, around, R / std::cos(M_PI / 64), 0, 0.06, 6, true);
    geometry::add_ring(pot, around, 0, 0, R / std::cos(M_PI / 64), 4, true);
    h.use_meshes({pot}, k);
  }
  const double m = sphere_mass(r, density);
  const double dt = M_PI * std::sqrt(0.5 * m / k) / 30;
  for (int step = 0; step < static_cast<int>(0.15 / dt); ++step) h.step(dt, {0, 0, -9.81});
  double z = 0;
  for (const Vec3& p : h.positions()) z += p.z;
  return {z / 300, static_cast<double>(meshed ? h.last_meshes().contacts.wall_contacts : h.last_walls().wall_contacts)};
}

TEST(MeshWall, MeshedCylinderHoldsTheSameBedAsTheAnalyticOne)
{
  // Two realizations of each (start lattices shifted by 0.10 and 0.13 r in
  // alternate layers): packings are chaotic, and one realization's mean
  // height moves by 0.7% between such starts, its wall contacts by 5%.
  SettledBed analytic{0, 0}, meshed{0, 0};
  for (double shift : {0.10, 0.13}) {
    const SettledBed a = settle_in_cylinder(false, shift), b = settle_in_cylinder(true, shift);
    analytic = {analytic.centre_height + 0.5 * a.centre_height, analytic.wall_contacts + 0.5 * a.wall_contacts};
    meshed = {meshed.centre_height + 0.5 * b.centre_height, meshed.wall_contacts + 0.5 * b.wall_contacts};
  }
  // The mean height within 2% (about four standard deviations of the
  // difference of two such means; one bead layer is a third of the height),
  // wall contacts within 15% (three).
  EXPECT_NEAR(meshed.centre_height, analytic.centre_height, 0.02 * analytic.centre_height);
  EXPECT_NEAR(meshed.wall_contacts, analytic.wall_contacts, 0.15 * analytic.wall_contacts);
  EXPECT_GT(analytic.wall_contacts, 50);  // the bed rests on the floor and leans on the side
  RecordProperty("centre_heights_m", std::to_string(analytic.centre_height) + " " + std::to_string(meshed.centre_height));
  RecordProperty("wall_contacts", std::to_string(analytic.wall_contacts) + " " + std::to_string(meshed.wall_contacts));
}

}  // namespace
}  // namespace millsim::testing
