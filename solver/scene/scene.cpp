// The typed scene and the checks that involve more than one key.

#include "scene.hpp"

#include "scene_validation.hpp"
#include "solver/errors.hpp"

#include <cmath>

namespace millsim::scene {

double ResolvedScene::real(const std::string& path) const { return std::get<double>(values.at(path).value); }
std::int64_t ResolvedScene::integer(const std::string& path) const { return std::get<std::int64_t>(values.at(path).value); }
const std::string& ResolvedScene::text(const std::string& path) const { return std::get<std::string>(values.at(path).value); }
Vector3 ResolvedScene::vector3(const std::string& path) const { return std::get<Vector3>(values.at(path).value); }

std::vector<std::string> ResolvedScene::table_names(const std::string& section) const
{
  std::vector<std::string> names;
  const std::string prefix = section + ".";
  for (const auto& path : sections)
    if (path.rfind(prefix, 0) == 0 && path.find('.', prefix.size()) == std::string::npos) names.push_back(path.substr(prefix.size()));
  return names;
}

long long Scene::step_count() const
{
  // The relative slack keeps end_time = n·time_step (in decimal) at n steps
  // despite binary round-off in the division.
  return static_cast<long long>(std::ceil(end_time / time_step * (1 - 1e-12)));
}

long long Scene::steps_per_output() const
{
  return std::max(1LL, static_cast<long long>(std::llround(output_interval / time_step)));
}

long long lattice_capacity(const Box& region, double radius)
{
  long long capacity = 1;
  for (int d = 0; d < 3; ++d) {
    const double span = region.upper[d] - region.lower[d];
    // 1e-9 relative slack: a box exactly n diameters wide holds n spheres.
    capacity *= std::max(0LL, static_cast<long long>(std::floor(span / (2 * radius) * (1 + 1e-9))));
  }
  return capacity;
}

namespace {

class SceneBuilder {
public:
  explicit SceneBuilder(ResolvedScene resolved) { scene_.resolved = std::move(resolved); }

  Scene build()
  {
    const ResolvedScene& r = scene_.resolved;
    scene_.end_time = r.real("simulation.end_time");
    scene_.time_step = r.real("simulation.time_step");
    scene_.gravity = r.vector3("simulation.gravity");
    scene_.seed = r.integer("simulation.seed");
    scene_.check_interval = r.integer("simulation.check_interval");
    scene_.output_interval = r.real("output.interval");
    scene_.progress_interval = r.real("output.progress_interval");

    if (scene_.time_step > scene_.end_time)
      fail("simulation.time_step", "expected at most simulation.end_time (" + format_value(scene_.end_time) + " s)");
    else if (scene_.output_interval < scene_.time_step)
      fail("output.interval", "expected at least simulation.time_step (" + format_value(scene_.time_step) + " s)");
    // 1e12 steps would take years; a value that large is a unit mistake.
    if (scene_.end_time / scene_.time_step > 1e12)
      fail("simulation.time_step", "expected end_time / time_step below 1e12 steps (check the units: seconds)");

    if (r.sections.count("domain")) {
      const Box box{r.vector3("domain.lower"), r.vector3("domain.upper")};
      if (box.upper[0] > box.lower[0] && box.upper[1] > box.lower[1] && box.upper[2] > box.lower[2])
        scene_.domain = box;
      else
        fail("domain.upper", "expected every component above domain.lower " + format_value(box.lower));
    }

    for (const auto& name : r.table_names("materials")) {
      const std::string p = "materials." + name + ".";
      scene_.materials.push_back({name, r.real(p + "density"), r.real(p + "youngs_modulus"), r.real(p + "poisson_ratio"),
                                  r.real(p + "sliding_friction"), r.real(p + "rolling_friction"), r.real(p + "damping_ratio")});
    }

    if (r.sections.count("particles")) build_particles();
    if (!issues_.empty()) throw InputError(issues_);
    return std::move(scene_);
  }

private:
  void fail(const std::string& path, std::string problem)
  {
    const auto& entry = scene_.resolved.values.at(path);
    const std::string file = entry.file == "default" ? scene_.resolved.file : entry.file;
    issues_.push_back({file, entry.line, path, format_value(entry.value), std::move(problem)});
  }

  void build_particles()
  {
    const ResolvedScene& r = scene_.resolved;
    ParticleBlock block{};
    const std::string& material = r.text("particles.material");
    block.material = -1;
    std::string known;
    for (std::size_t i = 0; i < scene_.materials.size(); ++i) {
      if (scene_.materials[i].name == material) block.material = static_cast<int>(i);
      known += (known.empty() ? "" : ", ") + scene_.materials[i].name;
    }
    if (block.material < 0)
      fail("particles.material", known.empty() ? "expected the name of a [materials.NAME] table, and the scene has none"
                                               : "expected the name of a [materials.NAME] table: " + known);
    block.count = r.integer("particles.count");
    block.radius = r.real("particles.radius");
    block.initial_velocity = r.vector3("particles.initial_velocity");
    block.region = {r.vector3("particles.region.lower"), r.vector3("particles.region.upper")};
    const long long capacity = lattice_capacity(block.region, block.radius);
    if (block.count > capacity)
      fail("particles.count", "expected at most " + std::to_string(capacity) + ": that many spheres of radius " +
                                  format_value(block.radius) + " m fit on the lattice in particles.region");
    if (scene_.domain) {
      for (int d = 0; d < 3; ++d) {
        if (block.region.lower[d] < scene_.domain->lower[d]) {
          fail("particles.region.lower", "expected inside the domain, whose lower corner is " + format_value(scene_.domain->lower));
          break;
        }
        if (block.region.upper[d] > scene_.domain->upper[d]) {
          fail("particles.region.upper", "expected inside the domain, whose upper corner is " + format_value(scene_.domain->upper));
          break;
        }
      }
    }
    scene_.particles = block;
  }

  Scene scene_{};
  std::vector<InputIssue> issues_;
};

}  // namespace

Scene load_scene(const std::string& file, const std::vector<std::string>& overrides)
{
  return SceneBuilder(resolve_scene(file, overrides)).build();
}

}  // namespace millsim::scene
