#include "dem_model.hpp"

#include "kernels/particle_growth.hpp"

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

DemModel::DemModel(const scene::Scene& scene, ParticleState& state, const MeshParts& meshes)
    : search_(grid_for(scene, state.size()), scene.contact.skin_ratio * 0.5 * scene.particles->largest_diameter(), state.size()),
      pairs_(coupling::upload_material_pairs(scene)),
      walls_device_(coupling::upload_walls(scene)),
      max_overlap_ratio_(scene.contact.max_overlap_ratio),
      largest_radius_(0.5 * scene.particles->largest_diameter() * scene.particles->initial_size_ratio),
      domain_(*scene.domain)
{
  if (walls_device_.extent(0) > 0) wall_contacts_ = WallContacts(walls_device_.extent(0));
  if (!meshes.parts.empty()) {
    std::vector<coupling::MeshPartInput> inputs;
    for (const auto& part : meshes.parts) {
      const coupling::WallStiffness k = coupling::wall_stiffness(scene, part.material);
      const auto& r = part.rotation;
      inputs.push_back({&part.mesh, part.material, k.per_radius, k.constant, {r.axis_point[0], r.axis_point[1], r.axis_point[2]},
                        {r.axis[0], r.axis[1], r.axis[2]}, r.turns()});
      rotations_.push_back(r);
    }
    try {
      mesh_walls_ = coupling::upload_mesh_walls(inputs, 0.5 * scene.particles->largest_diameter(), search_.skin(), scene.wear_coefficient);
    } catch (const std::invalid_argument& e) {
      throw InputError(InputIssue{scene.resolved.file, 0, "mesh_walls", "", e.what()});
    }
    mesh_contacts_.update(state, mesh_walls_, search_.permutation());  // before any rebuild: every history fresh
    angular_velocity_.assign(rotations_.size(), 0.0);
  }
  spectrum_.lowest_energy = scene.spectrum.lowest_energy;
  spectrum_.bins_per_decade = scene.spectrum.bins_per_decade;
  spectrum_.counts = View<long long*>("millsim::collision_counts",
                                      static_cast<std::size_t>(std::ceil(scene.spectrum.decades * scene.spectrum.bins_per_decade)));
}

void DemModel::update_contact_search(ParticleState& state, long long step, double time)
{
  if (!search_.needs_rebuild(state, growth_since_rebuild_)) return;
  growth_since_rebuild_ = 0;
  const int outside = search_.rebuild(state);
  if (walls_device_.extent(0) > 0) wall_contacts_.update(state, walls_device_, search_.skin(), search_.permutation());
  if (!rotations_.empty()) mesh_contacts_.update(state, mesh_walls_, search_.permutation());
  if (outside > 0)
    throw SimulationError(step, time, std::to_string(outside) + " particle(s)",
                          "left the domain [" + scene::format_value(domain_.lower) + ", " + scene::format_value(domain_.upper) +
                              "] m: they passed through a wall (too large a time step or too fast an impact?)");
}

void DemModel::compute_particle_forces(ParticleState& state, Real dt)
{
  particles_ = particle_contact_forces(state, search_.list(), pairs_, dt, spectrum_);
  if (walls_device_.extent(0) > 0)
    walls_ = wall_contact_forces(state, wall_contacts_, walls_device_, pairs_, dt);
}

void DemModel::compute_mesh_forces(ParticleState& state, Real dt, double time)
{
  if (!rotations_.empty()) {
    std::vector<double> angle(rotations_.size());
    for (std::size_t p = 0; p < rotations_.size(); ++p) {
      angle[p] = rotations_[p].angle(time);
      angular_velocity_[p] = rotations_[p].angular_velocity(time);
    }
    coupling::set_part_motion(mesh_walls_, host_parts_, angle, angular_velocity_);
    meshes_ = mesh_contact_forces(state, mesh_walls_, mesh_contacts_, pairs_, dt);
  }
}

void DemModel::check_overlaps(const ParticleState& state, long long step, double time) const
{
  const ContactSummary* worst = walls_.max_overlap_ratio > particles_.max_overlap_ratio ? &walls_ : &particles_;
  if (meshes_.contacts.max_overlap_ratio > worst->max_overlap_ratio) worst = &meshes_.contacts;
  if (worst->max_overlap_ratio > max_overlap_ratio_)
    throw SimulationError(step, time, "particle " + std::to_string(coupling::particle_id_at(state, worst->worst_particle)),
                          "overlap of " + percent(worst->max_overlap_ratio) + " of the radius exceeds contact.max_overlap_ratio (" +
                              percent(max_overlap_ratio_) + "): the contact is too soft for the impact, or the time step too large");
}

void DemModel::grow(ParticleState& state, Real factor)
{
  scale_particle_size(state, factor);
  growth_since_rebuild_ += (factor - 1) * largest_radius_;
  largest_radius_ *= factor;
}

std::vector<double> DemModel::drive_torques() const
{
  std::vector<double> torques(rotations_.size());
  for (std::size_t p = 0; p < torques.size(); ++p) torques[p] = -meshes_.torque[p];
  return torques;
}

double DemModel::drive_power() const
{
  double power = 0;
  for (std::size_t p = 0; p < rotations_.size(); ++p) power += -meshes_.torque[p] * angular_velocity_[p];
  return power;
}

std::vector<double> DemModel::wear_depth() const { return rotations_.empty() ? std::vector<double>{} : coupling::download_wear(mesh_walls_); }

std::vector<long long> DemModel::collision_counts() const { return coupling::download_counts(spectrum_.counts); }

}  // namespace millsim::dem
