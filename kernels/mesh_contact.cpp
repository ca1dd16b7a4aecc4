#include "mesh_contact.hpp"

#include "contact_sums.hpp"
#include "packed_rows.hpp"
#include "prefetch.hpp"
#include "sorted_lists.hpp"

namespace millsim {

using namespace contact_detail;

namespace {

// The deepest contact and the torque on each part.
struct MeshSums {
  ContactSums contacts;
  Real torque[max_mesh_parts];
  KOKKOS_INLINE_FUNCTION MeshSums()
  {
    for (int p = 0; p < max_mesh_parts; ++p) torque[p] = 0;
  }
  template <class Into, class From>
  KOKKOS_INLINE_FUNCTION static void accumulate(Into& into, const From& from)
  {
    ContactSums::accumulate(into.contacts, from.contacts);
    for (int p = 0; p < max_mesh_parts; ++p) into.torque[p] += from.torque[p];
  }
  KOKKOS_INLINE_FUNCTION MeshSums& operator+=(const MeshSums& o)
  {
    accumulate(*this, o);
    return *this;
  }
#if MILLSIM_KOKKOS_VOLATILE_JOIN
  KOKKOS_INLINE_FUNCTION void operator+=(const volatile MeshSums& o) volatile { accumulate(*this, o); }
#endif
};

// A triangle within a particle's reach.
struct Candidate {
  int triangle;
  int part;
  int feature;  // TriangleFeature
  Vec3 point;   // closest point, body frame of the part
  Vec3 offset;  // from it to the centre, body frame
  Real distance2;
};

// Triangles one particle may touch at once (a sphere in a corner of a finely
// meshed floor and wall sees a few dozen at most within its radius).
constexpr int max_candidates = 48;

// Global id of the edge or vertex of a candidate (-1 for a face).
KOKKOS_INLINE_FUNCTION int feature_id(const View<int* [7]>& topology, const Candidate& c)
{
  if (c.feature == triangle_face) return -1;
  if (c.feature <= triangle_edge_ca) return topology(c.triangle, c.feature);             // columns 1..3: edges
  return topology(c.triangle, 4 + (c.feature - triangle_vertex_a));                     // columns 4..6: vertices
}

KOKKOS_INLINE_FUNCTION bool triangle_has_edge(const View<int* [7]>& topology, int t, int edge)
{
  return topology(t, 1) == edge || topology(t, 2) == edge || topology(t, 3) == edge;
}

KOKKOS_INLINE_FUNCTION bool triangle_has_vertex(const View<int* [7]>& topology, int t, int vertex)
{
  return topology(t, 4) == vertex || topology(t, 5) == vertex || topology(t, 6) == vertex;
}

// Whether the counted edge contact `e` runs through `vertex`.
KOKKOS_INLINE_FUNCTION bool edge_has_vertex(const View<int* [7]>& topology, const Candidate& e, int vertex)
{
  const int first = e.feature - triangle_edge_ab;  // ab: a, b; bc: b, c; ca: c, a
  return topology(e.triangle, 4 + first) == vertex || topology(e.triangle, 4 + (first + 1) % 3) == vertex;
}

}  // namespace
}  // namespace millsim

namespace Kokkos {
template <>
struct reduction_identity<millsim::MeshSums> {
  KOKKOS_FORCEINLINE_FUNCTION static millsim::MeshSums sum() { return millsim::MeshSums(); }
};
}  // namespace Kokkos

namespace millsim {

void MeshContacts::update(const ParticleState& state, const MeshWalls& walls, const View<int*>& permutation)
{
  std::swap(particles_, previous_particles_);
  std::swap(history_, previous_history_);
  previous_count_ = count_;

  // The particles in the footprint, in index order: counted, then listed (in
  // arrays sized by the count, not by all the particles).
  const auto x = state.position;
  const RevolvedFootprint footprint = walls.footprint;
  const int n = static_cast<int>(state.size());
  Kokkos::parallel_reduce(
      "millsim::count_particles_near_meshes", range(n),
      KOKKOS_LAMBDA(const int i, int& sum) { sum += footprint.parts_near(row(x, i)) != 0 ? 1 : 0; }, count_);
  reserve_rows(particles_, static_cast<std::size_t>(count_), "millsim::mesh_candidates");
  reserve_rows(history_, static_cast<std::size_t>(count_), "millsim::mesh_history");
  const auto particles = particles_;
  Kokkos::parallel_scan(
      "millsim::particles_near_meshes", range(n), KOKKOS_LAMBDA(const int i, int& next, const bool final) {
        if (footprint.parts_near(row(x, i)) != 0) {
          if (final) particles(next) = i;
          ++next;
        }
      });

  // Each listed particle takes its histories from its old slot if it had one:
  // the old list is in increasing (old) index order, so a binary search finds it.
  const auto before = previous_particles_;
  const int before_count = previous_count_;
  const auto history = history_;
  const auto history_before = previous_history_;
  Kokkos::parallel_for(
      "millsim::carry_mesh_history", range(count_), KOKKOS_LAMBDA(const int q) {
        const int old_index = permutation(particles(q));
        const int lo = first_not_below(before, before_count, old_index);
        const bool had_one = lo < before_count && before(lo) == old_index;
        for (int k = 0; k < mesh_contacts_per_particle; ++k) history(q, k) = had_one ? history_before(lo, k) : MeshContact{{0, 0, 0}, -1};
      });
}

MeshContactSummary mesh_contact_forces(const ParticleState& state, MeshWalls& walls, MeshContacts& contacts,
                                       const MaterialPairTable& pairs, Real dt)
{
  // Rows with a constant stride on host layouts (packed_rows.hpp).
  const auto x = rows_of(state.position);
  const auto v = rows_of(state.velocity);
  const auto w = rows_of(state.angular_velocity);
  const auto force = rows_of(state.force);
  const auto torque = rows_of(state.torque);
  const auto material = state.material;
  const auto solids = state.solids;
  const auto parts = walls.parts;
  const auto corners = walls.corners;
  const auto topology = walls.topology;
  const auto area = walls.area;
  const auto bin_start = walls.bin_start;
  const auto bin_triangles = walls.bin_triangles;
  const RevolvedFootprint footprint = walls.footprint;
  const Real wear_coefficient = walls.wear_coefficient;
  // Only the threads' copies start each step from zero: where there are no
  // copies (Serial, GPU) the adds go into wear_depth itself.
  if (wear_coefficient > 0) walls.wear_added.reset_except(walls.wear_depth);
  const auto wear_added = walls.wear_added;
  const auto history = contacts.history();
  const auto candidates = contacts.particles();
  const int part_count = walls.part_count();
  const int triangles = walls.triangle_count();
  const int edges = walls.edge_count;
  const int candidate_count = contacts.count();
  // The candidates lie scattered over the particles' index range: a later
  // candidate's rows are asked for this far ahead (prefetch.hpp), its
  // velocity, spin, force and torque only if it touched a mesh in the step
  // before. 8: 4 and 16 measured the same on the full-size HIG5.
  constexpr int prefetch_distance = 8;

  MeshSums sums;
  Kokkos::parallel_reduce(
      "millsim::mesh_contact_forces", range(candidate_count),
      KOKKOS_LAMBDA(const int q, MeshSums& acc) {
        const int i = candidates(q);
        if (MILLSIM_PREFETCH && q + prefetch_distance < candidate_count) {
          const int later = candidates(q + prefetch_distance);
          prefetch_rows<PrefetchFor::reading>(x, later, later + 1);
          if (history(q + prefetch_distance, 0).feature != -1) {
            prefetch_rows<PrefetchFor::reading>(v, later, later + 1);
            prefetch_rows<PrefetchFor::reading>(w, later, later + 1);
            prefetch_rows<PrefetchFor::writing>(force, later, later + 1);
            prefetch_rows<PrefetchFor::writing>(torque, later, later + 1);
          }
        }
        const Vec3 x_i = row(x, i);
        const Real r_i = x(i, 3);

        // 1. Every triangle within reach, in each part's body frame.
        Candidate found[max_candidates];
        int count = 0;
        const unsigned near = footprint.parts_near(x_i);
        if (near == 0) {  // no wall within the reach and the skin: no contact (RevolvedFootprint)
          if (history(q, 0).feature != -1)
            for (int k = 0; k < mesh_contacts_per_particle; ++k) history(q, k).feature = -1;
          return;
        }
        for (int p = 0; p < part_count && (near >> p) != 0; ++p) {  // none left: done (most particles: at once)
          if (!((near >> p) & 1u)) continue;
          const MeshPart& part = parts(p);
          const PartMotion& m = part.motion;
          const Vec3 from_axis = x_i - m.axis_point;
          const Real axial = dot(from_axis, m.axis);
          if (!(axial >= part.axial_lower && axial <= part.axial_upper && dot(from_axis, from_axis) - axial * axial <= part.radial_reach2))
            continue;
          const Vec3 body = m.axis_point + rotate(from_axis, m.axis, m.cos_angle, -m.sin_angle);
          const Real coordinate[3] = {body.x, body.y, body.z};
          int cell[3];
          bool inside = true;
          for (int d = 0; d < 3; ++d) {
            const Real at = (coordinate[d] - part.bin_lower[d]) * part.bin_size_inverse;
            inside = inside && at >= 0 && at < part.bins[d];
            cell[d] = inside ? static_cast<int>(at) : 0;
          }
          if (!inside) continue;
          const int bin = part.first_bin + cell[0] + part.bins[0] * (cell[1] + part.bins[1] * cell[2]);
          for (int k = bin_start(bin); k < bin_start(bin + 1); ++k) {
            const int t = bin_triangles(k);
            // Farther from the triangle's plane than the radius: no contact,
            // without the closest-point search.
            const Vec3 a{corners(t, 0), corners(t, 1), corners(t, 2)};
            const Real height = dot(body - a, Vec3{corners(t, 9), corners(t, 10), corners(t, 11)});
            if (!(height * height < r_i * r_i)) continue;
            const Vec3 b{corners(t, 3), corners(t, 4), corners(t, 5)};
            const Vec3 c{corners(t, 6), corners(t, 7), corners(t, 8)};
            const TrianglePoint q = closest_point_on_triangle(body, a, b, c);
            const Vec3 d = body - q.point;
            const Real distance2 = dot(d, d);
            if (distance2 < r_i * r_i && distance2 > 0 && count < max_candidates)
              found[count++] = Candidate{t, p, q.feature, q.point, d, distance2};
          }
        }
        if (count == 0) {
          // Slots fill from the first, so a free first slot means no history
          // to clear (most particles, most steps: no store).
          if (history(q, 0).feature != -1)
            for (int k = 0; k < mesh_contacts_per_particle; ++k) history(q, k).feature = -1;
          return;
        }

        // 2. One contact per feature (the rules in mesh_contact.hpp).
        bool counted[max_candidates];
        for (int c = 0; c < count; ++c) counted[c] = found[c].feature == triangle_face;
        for (int pass = 0; pass < 2; ++pass) {  // edges, then vertices
          for (int c = 0; c < count; ++c) {
            const Candidate& candidate = found[c];
            const bool is_edge = candidate.feature >= triangle_edge_ab && candidate.feature <= triangle_edge_ca;
            const bool is_vertex = candidate.feature >= triangle_vertex_a;
            if ((pass == 0 && !is_edge) || (pass == 1 && !is_vertex)) continue;
            const int id = feature_id(topology, candidate);
            bool keep = true;
            for (int o = 0; o < count && keep; ++o) {
              if (o == c) continue;
              const Candidate& other = found[o];
              if (other.feature == triangle_face)
                keep = is_edge ? !triangle_has_edge(topology, other.triangle, id) : !triangle_has_vertex(topology, other.triangle, id);
              else if (!counted[o])
                continue;
              else if (other.feature <= triangle_edge_ca)  // a counted edge: the same one, or one through this vertex
                keep = is_edge ? feature_id(topology, other) != id : !edge_has_vertex(topology, other, id);
              else  // a counted vertex: the same one (an edge contact never touches a vertex region)
                keep = !(is_vertex && feature_id(topology, other) == id);
            }
            counted[c] = keep;
          }
        }
        // Ties: a sphere centred exactly over a shared edge finds the same
        // point as the face of both triangles (rounding decides the feature):
        // closest points of one part that coincide are one contact.
        const Real tie2 = Real(1e-12) * r_i * r_i;
        for (int c = 1; c < count; ++c)
          for (int o = 0; o < c && counted[c]; ++o) {
            const Vec3 apart = found[c].point - found[o].point;
            if (counted[o] && found[o].part == found[c].part && dot(apart, apart) < tie2) counted[c] = false;
          }

        // 3. The law for each counted contact, with the history kept by feature.
        MeshContact before[mesh_contacts_per_particle], after[mesh_contacts_per_particle];
        for (int k = 0; k < mesh_contacts_per_particle; ++k) {
          before[k] = history(q, k);
          after[k] = MeshContact{{0, 0, 0}, -1};
        }
        int kept = 0;
        const Vec3 v_i = row(v, i), w_i = row(w, i);
        const SolidMaterial& solid_i = solids(material(i));
        const Real m_i = solid_i.mass(r_i), s_i = solid_i.stiffness_factor(r_i);
        Vec3 f{0, 0, 0}, t{0, 0, 0};
        for (int c = 0; c < count; ++c) {
          if (!counted[c]) continue;
          const Candidate& contact = found[c];
          const MeshPart& part = parts(contact.part);
          const PartMotion& m = part.motion;
          const int id = feature_id(topology, contact);
          const int key = contact.feature == triangle_face
                              ? contact.triangle
                              : (contact.feature <= triangle_edge_ca ? triangles + id : triangles + edges + id);
          const Real distance = math::sqrt(contact.distance2);
          const Vec3 n = rotate((1 / distance) * contact.offset, m.axis, m.cos_angle, m.sin_angle);
          const Vec3 lever = rotate(contact.point - m.axis_point, m.axis, m.cos_angle, m.sin_angle);
          const Vec3 wall_velocity = m.angular_velocity * cross(m.axis, lever);

          Vec3 spring{0, 0, 0};
          for (int k = 0; k < mesh_contacts_per_particle; ++k)
            if (before[k].feature == key) spring = Vec3{before[k].spring[0], before[k].spring[1], before[k].spring[2]};

          ContactGeometry g;
          g.normal = n;
          g.overlap = r_i - distance;
          g.effective_mass = m_i;
          g.radius_i = r_i;
          g.radius_j = 0;
          g.inertia_i = sphere_inertia(m_i, r_i);
          g.inertia_j = 0;
          const Real s_w = part.stiffness_per_radius * r_i + part.stiffness_constant;
          const Real k_n = s_i * s_w / (s_i + s_w);
          // The part's spin enters the rolling resistance (relative rotation ω_i − Ω).
          const ContactResult r = linear_contact(law_parameters(pairs(material(i), part.material), k_n), g, v_i, w_i, wall_velocity,
                                                 m.angular_velocity * m.axis, dt, spring);
          if (kept < mesh_contacts_per_particle)
            after[kept++] = MeshContact{{static_cast<float>(spring.x), static_cast<float>(spring.y), static_cast<float>(spring.z)}, key};
          f = f + r.force;
          t = t + r.torque_i;
          // The part feels −F at its surface point, and the reaction of the
          // rolling resistance (torque_j of a wall).
          acc.torque[contact.part] += dot(r.torque_j, m.axis) - dot(cross(lever, r.force), m.axis);
          // Archard (paper Sec. 4.3): depth rate (k/H)·p·|v_slide| with p = F_n/A.
          if (wear_coefficient > 0 && r.normal_force > 0)
            wear_added.access()(contact.triangle) +=
                wear_coefficient * r.normal_force * norm(r.tangential_velocity) * dt / area(contact.triangle);
          acc.contacts.record_overlap(g.overlap, r_i, i, r.absorbed_power * dt);
        }
        for (int k = 0; k < mesh_contacts_per_particle; ++k) history(q, k) = after[k];
        add_to_row(force, i, f);
        add_to_row(torque, i, t);
      },
      Kokkos::Sum<MeshSums>(sums));
  if (wear_coefficient > 0) Kokkos::Experimental::contribute(walls.wear_depth, walls.wear_added);

  MeshContactSummary summary;
  summary.contacts = {sums.contacts.max_ratio, sums.contacts.worst, 0, sums.contacts.touching, sums.contacts.work};
  for (int p = 0; p < max_mesh_parts; ++p) summary.torque[p] = sums.torque[p];
  return summary;
}

}  // namespace millsim
