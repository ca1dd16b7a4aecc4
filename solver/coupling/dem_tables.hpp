#pragma once
// Host → device copies of the DEM's constant tables, and device → host copies
// of its counters.

#include "kernels/contact_forces.hpp"
#include "solver/scene/scene.hpp"

#include <vector>

namespace millsim::coupling {

MaterialPairTable upload_material_pairs(const scene::Scene& scene);

// Wall side of the series spring for a particle of radius r:
// s_w = per_radius·r + constant (one of the two is 0).
struct WallStiffness {
  Real per_radius;  // N/m²
  Real constant;    // N/m
};
WallStiffness wall_stiffness(const scene::Scene& scene, int material);

// Per scene material, what a sphere's mass and stiffness factor follow from:
// its density, and the same stiffness law as a wall of that material
// (Scene::stiffness_factor).
std::vector<SolidMaterial> solid_materials(const scene::Scene& scene);

// The scene's plane and cylinder walls, plus the six faces of the domain when
// domain.wall_material is set.
View<AnalyticWall*> upload_walls(const scene::Scene& scene);

std::vector<long long> download_counts(const View<long long*>& counts);

}  // namespace millsim::coupling
