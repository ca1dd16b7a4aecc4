#pragma once
#include "scene.hpp"

namespace millsim::scene {

// Parse FILE, apply the overrides, check every key against the schema and
// fill the defaults. Throws InputError with one issue per problem.
ResolvedScene resolve_scene(const std::string& file, const std::vector<std::string>& overrides);

}  // namespace millsim::scene
