#include "dem_model.hpp"

#include "solver/coupling/dem_tables.hpp"
#include "solver/coupling/particle_transfer.hpp"
#include "solver/errors.hpp"

#include <cmath>
#include <cstdio>

namespace millsim::dem {

namespace {

CellGrid grid_for(const scene::Scene& scene, std::size_t particle_count)
{
  const Real r_max = 0.5 * scene.particles->largest_diameter();
  const Real skin = scene.contact.skin_ratio * r_max;
  return make_cell_grid(scene.domain->lower.data(), scene.domain->upper.data(), 2 * r_max + skin, particle_count);
}

std::string percent(double ratio)
{
  char text[32];
  std::snprintf(text, sizeof text, "%.3g%%", 100 * ratio);
  return text;
}

}  // namespace

DemModel::DemModel(const scene::Scene& scene, ParticleState& state)
    : search_(grid_for(scene, state.size()), scene.contact.skin_ratio * 0.5 * scene.particles->largest_diameter(), state.size()),
      pairs_(coupling::upload_material_pairs(scene)),
      walls_device_(coupling::upload_walls(scene)),
      max_overlap_ratio_(scene.contact.max_overlap_ratio),
      domain_(*scene.domain)
{
  if (walls_device_.extent(0) > 0) wall_contacts_ = WallContacts(state.size(), walls_device_.extent(0));
  spectrum_.lowest_energy = scene.spectrum.lowest_energy;
  spectrum_.bins_per_decade = scene.spectrum.bins_per_decade;
  spectrum_.counts = View<long long*>("millsim::collision_counts",
                                      static_cast<std::size_t>(std::ceil(scene.spectrum.decades * scene.spectrum.bins_per_decade)));
}

void DemModel::update_contact_search(ParticleState& state, long long step, double time)
{
  if (!search_.needs_rebuild(state)) return;
  const int outside = search_.rebuild(state);
  if (walls_device_.extent(0) > 0) wall_contacts_.update(state, walls_device_, search_.skin(), search_.permutation());
  if (outside > 0)
    throw SimulationError(step, time, std::to_string(outside) + " particle(s)",
                          "left the domain [" + scene::format_value(domain_.lower) + ", " + scene::format_value(domain_.upper) +
                              "] m: they passed through a wall (too large a time step or too fast an impact?)");
}

void DemModel::compute_forces(ParticleState& state, Real dt, long long step, double time)
{
  particles_ = particle_contact_forces(state, search_.list(), pairs_, dt, spectrum_);
  if (walls_device_.extent(0) > 0)
    walls_ = wall_contact_forces(state, wall_contacts_, walls_device_, pairs_, dt);
  const ContactSummary& worst = walls_.max_overlap_ratio > particles_.max_overlap_ratio ? walls_ : particles_;
  if (worst.max_overlap_ratio > max_overlap_ratio_)
    throw SimulationError(step, time, "particle " + std::to_string(coupling::particle_id_at(state, worst.worst_particle)),
                          "overlap of " + percent(worst.max_overlap_ratio) + " of the radius exceeds contact.max_overlap_ratio (" +
                              percent(max_overlap_ratio_) + "): the contact is too soft for the impact, or the time step too large");
}

std::vector<long long> DemModel::collision_counts() const { return coupling::download_counts(spectrum_.counts); }

}  // namespace millsim::dem
