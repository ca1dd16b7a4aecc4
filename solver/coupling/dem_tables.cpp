#include "dem_tables.hpp"

namespace millsim::coupling {

MaterialPairTable upload_material_pairs(const scene::Scene& scene)
{
  const std::size_t n = scene.materials.size();
  MaterialPairTable table("millsim::material_pairs", n, n);
  auto host = Kokkos::create_mirror_view(table);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      const scene::PairProperties& p = scene.pairs[a][b];
      host(a, b) = {p.damping_ratio, scene.contact.tangential_stiffness_ratio, scene.contact.tangential_damping_ratio, p.sliding_friction,
                    p.rolling_friction};
    }
  Kokkos::deep_copy(table, host);
  return table;
}

namespace {

AnalyticWall wall_of(const scene::Scene& scene, WallShape shape, const scene::Vector3& point, const scene::Vector3& direction,
                     double radius, bool media_inside, int material)
{
  AnalyticWall w{};
  w.shape = shape;
  w.point = {point[0], point[1], point[2]};
  w.direction = {direction[0], direction[1], direction[2]};
  w.radius = radius;
  w.media_inside = media_inside ? 1 : 0;
  w.material = material;
  const WallStiffness s = wall_stiffness(scene, material);
  w.stiffness_per_radius = s.per_radius;
  w.stiffness_constant = s.constant;
  return w;
}

}  // namespace

WallStiffness wall_stiffness(const scene::Scene& scene, int material)
{
  // The wall side of the series spring is the stiffness factor of a sphere of
  // the wall's material with the particle's radius: s_w = κ·K_w·r.
  if (scene.contact.normal_stiffness) return {0, 2 * *scene.contact.normal_stiffness};
  return {scene.stiffness_factor(material, 1.0), 0};
}

std::vector<SolidMaterial> solid_materials(const scene::Scene& scene)
{
  std::vector<SolidMaterial> solids;
  for (std::size_t k = 0; k < scene.materials.size(); ++k) {
    const WallStiffness s = wall_stiffness(scene, static_cast<int>(k));
    solids.push_back(SolidMaterial{scene.materials[k].density, s.per_radius, s.constant});
  }
  return solids;
}

View<AnalyticWall*> upload_walls(const scene::Scene& scene)
{
  std::vector<AnalyticWall> walls;
  for (const auto& p : scene.plane_walls) {
    walls.push_back(wall_of(scene, WallShape::plane, p.point, p.normal, 0, false, p.material));
  }
  for (const auto& c : scene.cylinder_walls) {
    walls.push_back(wall_of(scene, WallShape::cylinder, c.point, c.axis, c.radius, c.media_inside, c.material));
  }
  if (scene.domain && scene.domain_wall_material) {
    const auto& d = *scene.domain;
    for (int k = 0; k < 3; ++k) {
      scene::Vector3 normal{0, 0, 0};
      normal[k] = 1;
      walls.push_back(wall_of(scene, WallShape::plane, d.lower, normal, 0, false, *scene.domain_wall_material));
      normal[k] = -1;
      walls.push_back(wall_of(scene, WallShape::plane, d.upper, normal, 0, false, *scene.domain_wall_material));
    }
  }
  View<AnalyticWall*> device("millsim::walls", walls.size());
  auto host = Kokkos::create_mirror_view(device);
  for (std::size_t k = 0; k < walls.size(); ++k) host(k) = walls[k];
  Kokkos::deep_copy(device, host);
  return device;
}

std::vector<long long> download_counts(const View<long long*>& counts)
{
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), counts);
  return std::vector<long long>(host.data(), host.data() + host.extent(0));
}

}  // namespace millsim::coupling
