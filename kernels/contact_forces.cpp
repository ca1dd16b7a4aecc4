#include "contact_forces.hpp"
#include "contact_lanes.hpp"
#include "contact_sums.hpp"
#include "ordered_sum.hpp"
#include "packed_rows.hpp"
#include "prefetch.hpp"
#include "sorted_lists.hpp"

#include <cmath>
#include <stdexcept>

namespace millsim {

using namespace contact_detail;

ContactSummary particle_contact_forces(const ParticleState& state, NeighborList& list, const MaterialPairTable& pairs, Real dt,
                                       const CollisionSpectrum& spectrum)
{
  // Rows with a constant stride on host layouts (packed_rows.hpp).
  const auto x = rows_of(state.position);
  const auto v = rows_of(state.velocity);
  const auto w = rows_of(state.angular_velocity);
  const auto force = rows_of(state.force);
  const auto torque = rows_of(state.torque);
  const auto material = state.material;
  const auto solids = state.solids;
  const auto offsets = list.offsets;
  const auto slots = list.slots;
  const auto cell_start = list.cell_start;
  const CellColouring colouring = list.colouring;
  const auto counts = spectrum.counts;
  const Real log_lowest = std::log10(spectrum.lowest_energy);
  const Real bins_per_decade = spectrum.bins_per_decade;
  const int last_bin = static_cast<int>(counts.extent(0)) - 1;
  const int cell_count = static_cast<int>(cell_start.extent(0)) - 1;
  // Host sweeps (units of whole z layers) go a row of cells at a time; a
  // unit of the GPU's colouring is one cell.
  const int row_cells = colouring.layers ? colouring.nx : 1;
  const int layer_cells = colouring.nx * colouring.ny;
  // An impact (the first step of a bead–bead overlap) into the spectrum, with
  // its normal energy ½·m*·v_n².
  const auto count_impact = KOKKOS_LAMBDA(const Real effective_mass, const Real normal_velocity)
  {
    const Real energy = Real(0.5) * effective_mass * normal_velocity * normal_velocity;
    const Real position = energy > 0 ? (math::log10(energy) - log_lowest) * bins_per_decade : Real(-1);
    if (position >= 0) {  // below the lowest edge: not counted (paper: lower limit 1e-15 J)
      const int bin = position < last_bin ? static_cast<int>(position) : last_bin;
      // atomic_add, not atomic_increment: Kokkos 4 deprecates the latter (kept only
      // with KOKKOS_ENABLE_DEPRECATED_CODE_4) and Kokkos 5 removes it.
      Kokkos::atomic_add(&counts(bin), 1LL);
    }
  };
  // The rows the pairs of cells [first, last) may read or add to (prefetch.hpp).
  const auto prefetch_cells = KOKKOS_LAMBDA(const int first, const int last)
  {
    if (first >= cell_count) return;
    const int from = cell_start(first), to = cell_start(last < cell_count ? last : cell_count);
    prefetch_rows<PrefetchFor::reading>(x, from, to);
    prefetch_rows<PrefetchFor::reading>(v, from, to);
    prefetch_rows<PrefetchFor::reading>(w, from, to);
    prefetch_rows<PrefetchFor::writing>(force, from, to);
    prefetch_rows<PrefetchFor::writing>(torque, from, to);
  };

  Kokkos::parallel_for(
      "millsim::clear_contact_forces", range(state.size()), KOKKOS_LAMBDA(const int i) {
        for (int d = 0; d < 3; ++d) force(i, d) = torque(i, d) = 0;
      });

  ContactSums total;
  for (int colour = 0; colour < colouring.colours(); ++colour) {
    ContactSums sums;
    ordered_sum(
        "millsim::particle_contact_forces", colouring.size(colour),
        KOKKOS_LAMBDA(const int q, ContactSums& acc) {
          int first_cell, last_cell;
          colouring.unit(colour, q, first_cell, last_cell);
#if MILLSIM_CONTACT_LANES
          // The walk writes every listed pair's owner and slot into the next
          // lane and advances past it only if the pair touches: it has no
          // branch on touching, which the CPU could not predict (one listed
          // pair in five to nine touches in the peer scene, at random) and
          // which, mispredicted, stalled the walk on each partner's load. A
          // full batch, and the last of a unit, is then gathered from the
          // state, evaluated (contact_lanes.hpp) and added to both beads'
          // rows, in the order the walk found the pairs. Nothing the walk
          // reads is written before its batch is evaluated, so deferring is
          // exact.
          ContactLanes lanes{};  // zeros in the lanes past a short batch (evaluate_contact_lanes)
          const auto evaluate = [&](const int used) {
            for (int k = 0; k < used; ++k) {
              const int i = lanes.owner[k];
              const PairSlot& slot = slots(lanes.slot[k]);
              const int j = lanes.partner[k] = slot.partner();
              const Real r_i = x(i, 3), r_j = x(j, 3);
              const Vec3 d = row(x, i) - row(x, j);
              const int material_i = material(i), material_j = material(j);
              const SolidMaterial &solid_i = solids(material_i), &solid_j = solids(material_j);
              lanes.set(k, d, dot(d, d), r_i, r_j, solid_i.mass(r_i), solid_j.mass(r_j), solid_i.stiffness_factor(r_i),
                        solid_j.stiffness_factor(r_j), row(v, i) - row(v, j), row(w, i), row(w, j), slot.spring,
                        pairs(material_i, material_j));
            }
            lanes.count = used;
            evaluate_contact_lanes(lanes, dt);
            for (int k = 0; k < used; ++k) {
              const int i = lanes.owner[k], j = lanes.partner[k];
              const Vec3 f{lanes.fx[k], lanes.fy[k], lanes.fz[k]};
              add_to_row(force, i, f);
              add_to_row(force, j, -f);
              add_to_row(torque, i, Vec3{lanes.tix[k], lanes.tiy[k], lanes.tiz[k]});
              add_to_row(torque, j, Vec3{lanes.tjx[k], lanes.tjy[k], lanes.tjz[k]});
              PairSlot& slot = slots(lanes.slot[k]);
              slot.spring[0] = static_cast<float>(lanes.spring_x[k]);
              slot.spring[1] = static_cast<float>(lanes.spring_y[k]);
              slot.spring[2] = static_cast<float>(lanes.spring_z[k]);
              if (!slot.touching()) count_impact(lanes.effective_mass[k], lanes.normal_velocity[k]);
              slot.set_touching(true);
              const Real r_i = lanes.radius_i[k], r_j = lanes.radius_j[k];
              acc.record_overlap(lanes.overlap[k], r_i < r_j ? r_i : r_j, i, lanes.absorbed_power[k] * dt);
            }
          };
          int lanes_used = 0;  // a local, not the lambda's: the walk keeps it in a register
          constexpr std::size_t slots_ahead = 2048 / sizeof(PairSlot);
#endif
          // A cell row's partners are in its own row and the next one, and in
          // three rows of the next layer (the half stencil, contact_search.cpp):
          // the rows the next cell row adds to these are asked for while this
          // one is swept.
          if (colouring.layers) {
            prefetch_cells(first_cell + row_cells, first_cell + 2 * row_cells);
            prefetch_cells(first_cell + layer_cells, first_cell + layer_cells + 2 * row_cells);
          }
          for (int row_cell = first_cell; row_cell < last_cell; row_cell += row_cells) {
            if (colouring.layers) {
              prefetch_cells(row_cell + 2 * row_cells, row_cell + 3 * row_cells);
              prefetch_cells(row_cell + layer_cells + 2 * row_cells, row_cell + layer_cells + 3 * row_cells);
            }
#if MILLSIM_CONTACT_LANES
            for (int i = cell_start(row_cell); i < cell_start(row_cell + row_cells); ++i) {
              const Vec3 x_i = row(x, i);
              const Real r_i = x(i, 3);
              const int slot_end = offsets(i + 1);
              // The slots 2 kB ahead (about 25 beads' worth) asked for: the
              // hardware's stream prefetcher alone left the walk waiting on
              // them (docs/performance.md, thirty-fourth session).
              prefetch_entry<PrefetchFor::writing>(slots, static_cast<std::size_t>(slot_end) + slots_ahead);
              // The bead's slots, at most a batch's worth at a time (one
              // chunk but for beads with more listed pairs than lanes): the
              // batch is evaluated before a chunk that might not fit, so the
              // walk over a chunk has no call in it, and keeps its pointers
              // and the bead's values in registers.
              for (int chunk = offsets(i); chunk < slot_end; chunk += ContactLanes::capacity) {
                const int chunk_end = slot_end - chunk < ContactLanes::capacity ? slot_end : chunk + ContactLanes::capacity;
                if (lanes_used + (chunk_end - chunk) > ContactLanes::capacity) {
                  evaluate(lanes_used);
                  lanes_used = 0;
                }
                for (int s = chunk; s < chunk_end; ++s) {
                  PairSlot& slot = slots(s);
                  const std::uint32_t link = slot.link;
                  const int j = static_cast<int>(link >> 1);
                  const Vec3 d = x_i - row(x, j);
                  const Real reach = r_i + x(j, 3);
                  const Real distance2 = dot(d, d);
                  const unsigned touches = static_cast<unsigned>(distance2 < reach * reach) &
                                           static_cast<unsigned>(distance2 > negligible_square);  // and centres apart: n needs |d| > 0
                  lanes.owner[lanes_used] = i;
                  lanes.slot[lanes_used] = s;
                  lanes_used += static_cast<int>(touches);
                  if (link & ~touches & 1u) {  // the contact has ended (rare): its history goes
                    slot.set_touching(false);
                    for (int k = 0; k < 3; ++k) slot.spring[k] = 0;
                  }
                }
              }
            }
#else
            for (int i = cell_start(row_cell); i < cell_start(row_cell + row_cells); ++i) {
              const Vec3 x_i = row(x, i), v_i = row(v, i), w_i = row(w, i);
              const Real r_i = x(i, 3);
              const int material_i = material(i);
              const SolidMaterial& solid_i = solids(material_i);
              const Real m_i = solid_i.mass(r_i), s_i = solid_i.stiffness_factor(r_i);
              Vec3 f{0, 0, 0}, t{0, 0, 0};
              const int slot_end = offsets(i + 1);
              for (int s = offsets(i); s < slot_end; ++s) {
                PairSlot& slot = slots(s);
                const int j = slot.partner();
                // Position and radius of the partner come in one 32-byte row.
                const Vec3 d = x_i - row(x, j);
                const Real r_j = x(j, 3);
                const Real reach = r_i + r_j;
                const Real distance2 = dot(d, d);
                // Most listed pairs are within the skin but apart: decide on the
                // squared distance, and touch their history only if they were in contact.
                if (!(distance2 < reach * reach) || !(distance2 > negligible_square)) {  // apart, or centres coincide
                  if (slot.touching()) {
                    slot.set_touching(false);
                    for (int k = 0; k < 3; ++k) slot.spring[k] = 0;
                  }
                  continue;
                }
                const Real distance = math::sqrt(distance2);
                const Real inverse_distance = inverse_of_root(distance, distance2);
                const Real overlap = reach - distance;
                // m* = m_i m_j/(m_i + m_j) and k_n = s_i s_j/(s_i + s_j) (series
                // springs) with one division between them.
                const int material_j = material(j);
                const SolidMaterial& solid_j = solids(material_j);
                const Real m_j = solid_j.mass(r_j), s_j = solid_j.stiffness_factor(r_j);
                const Real m_sum = m_i + m_j, s_sum = s_i + s_j;
                const Real inverse = 1 / (m_sum * s_sum);
                ContactGeometry g;
                g.normal = inverse_distance * d;
                g.overlap = overlap;
                g.effective_mass = m_i * m_j * s_sum * inverse;
                g.radius_i = r_i;
                g.radius_j = r_j;
                g.inertia_i = sphere_inertia(m_i, r_i);
                g.inertia_j = sphere_inertia(m_j, r_j);
                const Real k_n = s_i * s_j * m_sum * inverse;
                Vec3 xi{slot.spring[0], slot.spring[1], slot.spring[2]};
                const ContactResult r =
                    linear_contact(law_parameters(pairs(material_i, material_j), k_n), g, v_i, w_i, row(v, j), row(w, j), dt, xi);
                slot.spring[0] = static_cast<float>(xi.x);
                slot.spring[1] = static_cast<float>(xi.y);
                slot.spring[2] = static_cast<float>(xi.z);
                f = f + r.force;
                t = t + r.torque_i;
                // Newton's third law. No other thread writes to j: the colouring.
                add_to_row(force, j, -r.force);
                add_to_row(torque, j, r.torque_j);
                // Impact: the first step of overlap.
                if (!slot.touching()) count_impact(g.effective_mass, r.normal_velocity);
                slot.set_touching(true);
                acc.record_overlap(overlap, r_i < r_j ? r_i : r_j, i, r.absorbed_power * dt);
              }
              add_to_row(force, i, f);
              add_to_row(torque, i, t);
            }
#endif
          }
#if MILLSIM_CONTACT_LANES
          evaluate(lanes_used);
#endif
        },
        sums);
    ContactSums::accumulate(total, sums);
  }
  return {total.max_ratio, total.worst, total.touching, 0, total.work};
}

WallContacts::WallContacts(std::size_t wall_count)
    : particles_("millsim::wall_candidates", 0),
      previous_particles_("millsim::wall_candidates_before", 0),
      offsets_("millsim::wall_contact_offsets", 1),
      previous_offsets_("millsim::wall_contact_offsets_before", 1),
      contacts_("millsim::wall_contacts", 0),
      previous_contacts_("millsim::wall_contacts_before", 0)
{
  if (wall_count >= (std::size_t(1) << 31)) throw std::length_error("more than 2^31 analytic walls");
}

void WallContacts::update(const ParticleState& state, const View<AnalyticWall*>& walls, Real margin, const View<int*>& permutation)
{
  std::swap(particles_, previous_particles_);
  std::swap(offsets_, previous_offsets_);
  std::swap(contacts_, previous_contacts_);
  previous_count_ = count_;
  const int wall_count = static_cast<int>(walls.extent(0));

  const auto x = state.position;
  const int n = static_cast<int>(state.size());
  const auto near = KOKKOS_LAMBDA(const int i, const int k)
  {
    Vec3 normal;
    return wall_gap(walls(k), Vec3{x(i, 0), x(i, 1), x(i, 2)}, normal) < x(i, 3) + margin;
  };
  const auto walls_near = KOKKOS_LAMBDA(const int i)
  {
    int c = 0;
    for (int k = 0; k < wall_count; ++k) c += near(i, k) ? 1 : 0;
    return c;
  };

  // The particles near a wall, in index order, each with its number of walls
  // near (counted, then listed, in arrays sized by the count, not by all the
  // particles); the numbers then become offsets.
  Kokkos::parallel_reduce(
      "millsim::count_particles_near_walls", range(n), KOKKOS_LAMBDA(const int i, int& sum) { sum += walls_near(i) > 0 ? 1 : 0; },
      count_);
  reserve_rows(particles_, static_cast<std::size_t>(count_), "millsim::wall_candidates");
  reserve_rows(offsets_, static_cast<std::size_t>(count_) + 1, "millsim::wall_contact_offsets");
  const auto particles = particles_;
  const auto offsets = offsets_;
  Kokkos::parallel_scan(
      "millsim::particles_near_walls", range(n), KOKKOS_LAMBDA(const int i, int& next, const bool final) {
        const int c = walls_near(i);
        if (c > 0) {
          if (final) {
            particles(next) = i;
            offsets(next) = c;
          }
          ++next;
        }
      });
  const int count = count_;
  int total = 0;
  Kokkos::parallel_scan(
      "millsim::wall_contact_offsets", Kokkos::RangePolicy<ExecutionSpace>(0, count + 1),
      KOKKOS_LAMBDA(const int q, int& sum, const bool final) {
        const int c = q < count ? offsets(q) : 0;
        if (final) offsets(q) = sum;
        sum += c;
      },
      total);
  reserve_rows(contacts_, static_cast<std::size_t>(total), "millsim::wall_contacts");

  // Each listed pair takes its history from the old list if it was there:
  // the old candidates are in increasing (old) index order, so a binary
  // search finds the particle, and its few walls are scanned.
  const auto before = previous_particles_;
  const auto offsets_before = previous_offsets_;
  const auto contacts_before = previous_contacts_;
  const int before_count = previous_count_;
  const auto contacts = contacts_;
  Kokkos::parallel_for(
      "millsim::carry_wall_history", range(count), KOKKOS_LAMBDA(const int q) {
        const int i = particles(q);
        const int old_index = permutation(i);
        const int lo = first_not_below(before, before_count, old_index);
        int o = 0, o_end = 0;  // the old contacts of this particle, in wall order
        if (lo < before_count && before(lo) == old_index) {
          o = offsets_before(lo);
          o_end = offsets_before(lo + 1);
        }
        int e = offsets(q);
        for (int k = 0; k < wall_count; ++k) {
          if (!near(i, k)) continue;
          while (o < o_end && contacts_before(o).wall() < k) ++o;
          contacts(e++) = o < o_end && contacts_before(o).wall() == k ? contacts_before(o) : WallContact::fresh(k);
        }
      });
}

ContactSummary wall_contact_forces(const ParticleState& state, WallContacts& contacts, const View<AnalyticWall*>& walls,
                                   const MaterialPairTable& pairs, Real dt)
{
  const auto candidates = contacts.particles();
  const int candidate_count = contacts.count();
  // Rows with a constant stride on host layouts (packed_rows.hpp).
  const auto x = rows_of(state.position);
  const auto v = rows_of(state.velocity);
  const auto w = rows_of(state.angular_velocity);
  const auto force = rows_of(state.force);
  const auto torque = rows_of(state.torque);
  const auto material = state.material;
  const auto solids = state.solids;
  const auto offsets = contacts.offsets();
  const auto wall_contacts = contacts.contacts();

  ContactSums sums;
  Kokkos::parallel_reduce(
      "millsim::wall_contact_forces", range(candidate_count),
      KOKKOS_LAMBDA(const int q, ContactSums& acc) {
        const int i = candidates(q);
        const Vec3 x_i = row(x, i), v_i = row(v, i), w_i = row(w, i);
        const Real r_i = x(i, 3);
        const int material_i = material(i);
        const SolidMaterial& solid_i = solids(material_i);
        const Real m_i = solid_i.mass(r_i), s_i = solid_i.stiffness_factor(r_i);
        Vec3 f{0, 0, 0}, t{0, 0, 0};
        for (int e = offsets(q); e < offsets(q + 1); ++e) {
          WallContact& h = wall_contacts(e);
          const int k = h.wall();
          const AnalyticWall& wall = walls(k);
          Vec3 n;
          const Real gap = wall_gap(wall, x_i, n);
          const Real overlap = r_i - gap;
          if (!(overlap > 0)) {
            if (h.touching()) {  // write the history only when a contact ends
              h = WallContact::fresh(k);
            }
            continue;
          }
          ContactGeometry g;
          g.normal = n;
          g.overlap = overlap;
          g.effective_mass = m_i;
          g.radius_i = r_i;
          g.radius_j = 0;
          g.inertia_i = sphere_inertia(m_i, r_i);
          g.inertia_j = 0;
          const Real s_w = wall.stiffness_per_radius * r_i + wall.stiffness_constant;
          const Real k_n = s_i * s_w / (s_i + s_w);
          Vec3 xi{h.spring[0], h.spring[1], h.spring[2]};
          const ContactResult r =
              linear_contact(law_parameters(pairs(material_i, wall.material), k_n), g, v_i, w_i, Vec3{0, 0, 0}, Vec3{0, 0, 0}, dt, xi);
          h = WallContact{{static_cast<float>(xi.x), static_cast<float>(xi.y), static_cast<float>(xi.z)}, h.link | 1u};
          f = f + r.force;
          t = t + r.torque_i;
          acc.record_overlap(overlap, r_i, i, r.absorbed_power * dt);
        }
        add_to_row(force, i, f);
        add_to_row(torque, i, t);
      },
      Kokkos::Sum<ContactSums>(sums));
  return {sums.max_ratio, sums.worst, 0, sums.touching, sums.work};
}

}  // namespace millsim
