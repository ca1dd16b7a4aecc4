#include "saved_bed.hpp"

#include "solver/coupling/dem_tables.hpp"
#include "solver/errors.hpp"
#include "solver/io/hdf5_file.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace millsim::dem {

namespace {

// A problem with the run that particles.restart_from names.
InputError restart_error(const scene::Scene& s, const std::string& problem)
{
  return InputError(s.resolved.issue("particles.restart_from", problem));
}

}  // namespace

Insertion load_saved_bed(const scene::Scene& s)
{
  const scene::ParticleBlock& block = *s.particles;
  const std::filesystem::path run = *block.restart_from;

  // This scene's index of each of the earlier run's materials (by name; −1
  // where this scene lacks it).
  std::vector<std::string> saved_materials;
  try {
    for (const auto& m : scene::load_scene((run / "scene.toml").string()).materials) saved_materials.push_back(m.name);
  } catch (const InputError& e) {
    throw restart_error(s, "expected a run directory whose scene.toml loads; " + e.issues().front().message());
  }
  std::vector<int> scene_material(saved_materials.size(), -1);
  for (std::size_t m = 0; m < saved_materials.size(); ++m)
    for (std::size_t j = 0; j < s.materials.size(); ++j)
      if (s.materials[j].name == saved_materials[m]) scene_material[m] = static_cast<int>(j);

  Insertion result;
  auto& p = result.particles;
  p.solids = coupling::solid_materials(s);
  std::vector<double> position, velocity, spin, radius, material, id;
  try {
    const io::Hdf5Handle file = io::open_hdf5_file((run / "results.h5").string());
    const std::vector<double> times = io::read_real_dataset(file.id(), "time");
    if (times.empty()) throw restart_error(s, "expected a run with at least one complete frame; " + run.string() + " has none");
    char frame[64];
    std::snprintf(frame, sizeof frame, "frames/%06zu/particles/", times.size() - 1);
    const std::string group = frame;
    position = io::read_real_dataset(file.id(), group + "position");
    velocity = io::read_real_dataset(file.id(), group + "velocity");
    spin = io::read_real_dataset(file.id(), group + "angular_velocity");
    radius = io::read_real_dataset(file.id(), group + "radius");
    material = io::read_real_dataset(file.id(), group + "material");
    id = io::read_real_dataset(file.id(), group + "id");
    result.report.saved_time = times.back();
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw restart_error(s, "expected the particles of a millsim run's last frame in " + (run / "results.h5").string() + ": " + e.what());
  }
  const std::size_t n = radius.size();
  if (n == 0 || position.size() != 3 * n || velocity.size() != 3 * n || spin.size() != 3 * n || material.size() != n || id.size() != n)
    throw restart_error(s, "expected particles with position, velocity, angular_velocity, radius, material and id in the last frame");

  // Rows in id order, so the particles keep their ids.
  std::vector<std::size_t> row(n, n);
  for (std::size_t k = 0; k < n; ++k) {
    const double i = id[k];
    if (!(i >= 0 && i < static_cast<double>(n)) || row[static_cast<std::size_t>(i)] != n)
      throw restart_error(s, "expected the ids 0.." + std::to_string(n - 1) + " once each in the last frame");
    row[static_cast<std::size_t>(i)] = k;
  }

  // 1e-9 relative: the saved radius of a particle that grew to full size
  // carries the round-off of its growth steps.
  const double d_min = block.smallest_diameter() * (1 - 1e-9), d_max = block.largest_diameter() * (1 + 1e-9);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = row[i];
    const auto saved = static_cast<std::size_t>(material[k]);
    if (saved >= saved_materials.size())
      throw restart_error(s, "expected material indices of the earlier run's scene.toml; particle " + std::to_string(i) + " has " +
                                 std::to_string(saved));
    const int m = scene_material[saved];
    if (m < 0) throw restart_error(s, "expected this scene to define material '" + saved_materials[saved] + "' of the saved particles");
    const double r = radius[k];
    if (!(2 * r >= d_min && 2 * r <= d_max))
      throw InputError(InputIssue{
          s.resolved.file, 0, "particles.sizes",
          "diameters " + scene::format_value(block.smallest_diameter()) + " to " + scene::format_value(block.largest_diameter()) + " m",
          "expected the size distribution to cover the saved diameters of particles.restart_from; particle " + std::to_string(i) +
              " has " + scene::format_value(2 * r) + " m" +
              (2 * r < d_min ? " (a run saved before its growth_time was over holds particles below their full size)" : "")});
    const std::array<double, 3> x{position[3 * k], position[3 * k + 1], position[3 * k + 2]};
    if (s.domain)
      for (int d = 0; d < 3; ++d)
        if (!(x[d] >= s.domain->lower[d] && x[d] <= s.domain->upper[d]))
          throw restart_error(s, "expected the saved particles inside the domain [" + scene::format_value(s.domain->lower) + ", " +
                                     scene::format_value(s.domain->upper) + "]; particle " + std::to_string(i) + " is at " +
                                     scene::format_value(scene::Vector3{x[0], x[1], x[2]}));
    const double density = s.materials[static_cast<std::size_t>(m)].density;
    p.position.push_back(x);
    p.velocity.push_back({velocity[3 * k], velocity[3 * k + 1], velocity[3 * k + 2]});
    p.angular_velocity.push_back({spin[3 * k], spin[3 * k + 1], spin[3 * k + 2]});
    p.radius.push_back(r);
    p.material.push_back(m);
    const double volume = 4.0 / 3.0 * M_PI * r * r * r;
    result.report.mass += density * volume;
    result.report.solid_volume += volume;
  }
  result.report.count = n;
  return result;
}

}  // namespace millsim::dem
