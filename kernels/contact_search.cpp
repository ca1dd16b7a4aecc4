#include "contact_search.hpp"
#include "packed_rows.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace millsim {

CellGrid make_cell_grid(const Real lower[3], const Real upper[3], Real min_cell_size, std::size_t particle_count)
{
  CellGrid grid;
  const double max_cells = std::max(8.0 * static_cast<double>(particle_count), 32768.0);
  Real size = min_cell_size;
  for (;;) {
    double cells = 1;
    for (int d = 0; d < 3; ++d) cells *= std::max(1.0, std::floor((upper[d] - lower[d]) / size));
    if (cells <= max_cells) break;
    size *= 1.1;
  }
  // dims cells of size ≥ `size` per axis; then one cell size, the largest
  // L/dims, so the cells cover every axis completely (recomputing dims from
  // the stretched size could round one cell away).
  grid.cell_size = size;
  for (int d = 0; d < 3; ++d) {
    grid.lower[d] = lower[d];
    grid.dims[d] = std::max(1, static_cast<int>(std::floor((upper[d] - lower[d]) / size)));
    // 1e-12 relative: dims·cell_size ≥ L despite the rounding of L/dims.
    grid.cell_size = std::max(grid.cell_size, (upper[d] - lower[d]) / grid.dims[d] * (1 + 1e-12));
  }
  return grid;
}

namespace {

struct CellIndexer {
  Real lower0, lower1, lower2, inverse_size;
  int nx, ny, nz;

  explicit CellIndexer(const CellGrid& g)
      : lower0(g.lower[0]), lower1(g.lower[1]), lower2(g.lower[2]), inverse_size(1 / g.cell_size), nx(g.dims[0]), ny(g.dims[1]), nz(g.dims[2])
  {
  }
  // Clamped into the grid: a particle outside still gets a cell (and is
  // counted as outside by the caller) so no index runs out of bounds.
  KOKKOS_INLINE_FUNCTION int axis(Real x, Real lower, int n, bool& outside) const
  {
    const Real u = (x - lower) * inverse_size;
    if (!(u >= 0)) {
      outside = true;
      return 0;
    }
    if (u >= n) {
      outside = outside || u > n + Real(1e-9);
      return n - 1;
    }
    return static_cast<int>(u);
  }
  KOKKOS_INLINE_FUNCTION int cell(int ix, int iy, int iz) const { return ix + nx * (iy + ny * iz); }
};

// Calls visit(j, near) for every particle j > i in the cells around particle
// i, `near` telling whether j is within contact distance plus skin of i: a
// value, not a branch, so that the callers count and store without a jump
// that the random outcome would mispredict. Particles are sorted by cell, so
// those are in i's cell after i and in the later of the 27 cells around it.
// The three cells of a row (along x) hold consecutive indices, so each row is
// one index range: the rows y ≥ iy of i's layer and y = iy − 1 .. iy + 1 of
// the next, scanned in that order (earlier cells of i's own row hold only
// j < i).
struct LaterNeighbours {
  CellIndexer indexer;
  View<Real* [4]> x;  // x, y, z, radius
  View<int*> cell_start;
  Real skin;

  template <class Visit>
  KOKKOS_INLINE_FUNCTION void operator()(const int i, Visit&& visit) const
  {
    bool out = false;
    const Real x_i = x(i, 0), y_i = x(i, 1), z_i = x(i, 2), r_i = x(i, 3);
    const int ix = indexer.axis(x_i, indexer.lower0, indexer.nx, out);
    const int iy = indexer.axis(y_i, indexer.lower1, indexer.ny, out);
    const int iz = indexer.axis(z_i, indexer.lower2, indexer.nz, out);
    const int cx_lo = ix > 0 ? ix - 1 : 0, cx_hi = ix + 1 < indexer.nx ? ix + 1 : ix;
    for (int cz = iz; cz <= iz + 1 && cz < indexer.nz; ++cz) {
      for (int cy = cz == iz ? iy : iy - 1; cy <= iy + 1; ++cy) {
        if (cy < 0 || cy >= indexer.ny) continue;
        const int first = cell_start(indexer.cell(cx_lo, cy, cz)), last = cell_start(indexer.cell(cx_hi, cy, cz) + 1);
        for (int j = first > i ? first : i + 1; j < last; ++j) {
          const Real dx = x_i - x(j, 0), dy = y_i - x(j, 1), dz = z_i - x(j, 2);
          const Real reach = r_i + x(j, 3) + skin;
          visit(j, dx * dx + dy * dy + dz * dz < reach * reach);
        }
      }
    }
  }
};

// field(i) for a rank-1 field (c is then 0), field(i, c) for rank 2. The
// rank is decided here, not in the kernels' lambdas: CUDA's extended
// lambdas cannot capture a variable first inside `if constexpr`.
template <class Field>
KOKKOS_INLINE_FUNCTION typename Field::reference_type element(const Field& field, int i, int c)
{
  if constexpr (Field::rank == 1) {
    (void)c;
    return field(i);
  } else {
    return field(i, c);
  }
}

// `count` values of type T laid over the search's scratch memory, from its
// `first` value of that type on.
template <class T>
Kokkos::View<T*, DeviceType, Kokkos::MemoryTraits<Kokkos::Unmanaged>> in_scratch(const View<Real* [2]>& scratch, std::size_t count,
                                                                                 std::size_t first = 0)
{
  return Kokkos::View<T*, DeviceType, Kokkos::MemoryTraits<Kokkos::Unmanaged>>(reinterpret_cast<T*>(scratch.data()) + first, count);
}

// Reorders field (rank 1 or 2) by permutation (new index → old index)
// through the scratch memory, as many columns at a time as fit in its 16
// bytes per particle.
template <class Field>
void permute(const Field& field, const View<Real* [2]>& scratch, const View<int*>& permutation)
{
  using Value = typename Field::non_const_value_type;
  static_assert(sizeof(Value) <= 2 * sizeof(Real), "permute: one column wider than the scratch");
  const int n = static_cast<int>(permutation.extent(0));
  const int columns = Field::rank == 1 ? 1 : static_cast<int>(field.extent(1));
  const int per_pass = static_cast<int>(2 * sizeof(Real) / sizeof(Value));
  for (int first = 0; first < columns; first += per_pass) {
    const int width = columns - first < per_pass ? columns - first : per_pass;
    const auto buffer = in_scratch<Value>(scratch, static_cast<std::size_t>(n) * width);
    Kokkos::parallel_for(
        "millsim::permute_gather", range(n), KOKKOS_LAMBDA(const int i) {
          const int from = permutation(i);
          for (int c = 0; c < width; ++c) buffer(i * width + c) = element(field, from, first + c);
        });
    Kokkos::parallel_for(
        "millsim::permute_store", range(n), KOKKOS_LAMBDA(const int i) {
          for (int c = 0; c < width; ++c) element(field, i, first + c) = buffer(i * width + c);
        });
  }
}

// The reference positions of the displacement check, in single precision in
// the scratch (x, y, z and an unused fourth float per particle).
using ReferencePositions = Kokkos::View<float* [4], DeviceType, Kokkos::MemoryTraits<Kokkos::Unmanaged>>;

ReferencePositions reference_positions(const View<Real* [2]>& scratch)
{
  return ReferencePositions(reinterpret_cast<float*>(scratch.data()), scratch.extent(0));
}

// ContactSearch::needs_rebuild's test for particles [from, to) on packed rows
// (4 doubles of position and radius, 4 floats of reference position): 1 if
// any has moved more than `allowed` less its reference's rounding.
KOKKOS_INLINE_FUNCTION int moved_beyond(const Real* __restrict__ x, const float* __restrict__ x0, const int from, const int to,
                                        const Real allowed, const Real rounding)
{
  int any = 0;
  for (int i = from; i < to; ++i) {
    const Real x0x = x0[4 * i], x0y = x0[4 * i + 1], x0z = x0[4 * i + 2];
    const Real dx = x[4 * i] - x0x, dy = x[4 * i + 1] - x0y, dz = x[4 * i + 2] - x0z;
    const Real slack = allowed - rounding * (math::fabs(x0x) + math::fabs(x0y) + math::fabs(x0z));
    any |= static_cast<int>(!(slack > 0)) | static_cast<int>(!(dx * dx + dy * dy + dz * dz <= slack * slack));  // no branch: vectorised
  }
  return any;
}

NeighborList allocate_list(std::size_t particles, std::size_t slots)
{
  NeighborList list;
  list.offsets = View<int*>("millsim::neighbor_offsets", particles + 1);
  list.slots = View<PairSlot*>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "millsim::neighbor_slots"), slots);
  return list;
}

}  // namespace

ContactSearch::ContactSearch(const CellGrid& grid, Real skin, std::size_t particle_count)
    : grid_(grid),
      skin_(skin),
      permutation_("millsim::permutation", particle_count),
      cell_start_("millsim::cell_start", static_cast<std::size_t>(grid.cell_count()) + 1),
      current_(allocate_list(particle_count, 0)),
      // One row more than particles: the carried offsets need N + 1 ints.
      scratch_(Kokkos::view_alloc(Kokkos::WithoutInitializing, "millsim::search_scratch"), particle_count + 1)
{
  if (particle_count >= (std::size_t(1) << 31)) throw std::length_error("more than 2^31 particles");
  // No reference positions yet: infinitely far, so the first check asks for a build.
  Kokkos::deep_copy(reference_positions(scratch_), std::numeric_limits<float>::infinity());
}

bool ContactSearch::needs_rebuild(const ParticleState& state, Real growth) const
{
  const Real allowed = 0.5 * skin_ - growth;
  if (!(allowed > 0)) return true;
  const auto x = state.position;
  const auto x0 = reference_positions(scratch_);  // the positions at the last build, rounded to float
  // Rounding a coordinate c to float moves it by at most |c|·2⁻²⁴, and the
  // reference point by at most 2⁻²⁴·(|x0| + |y0| + |z0|): the true
  // displacement is within the computed one plus that, so the computed one
  // is held to allowed minus that.
  const Real rounding = Real(1) / (1 << 24);
  int moved = 0;
  if (packed_rows(x) && packed_rows(x0)) {
    // In blocks of particles through plain pointers, which the compiler
    // vectorises (packed_rows.hpp); the same test.
    const int n = static_cast<int>(state.size());
    constexpr int block = 1024;
    Kokkos::parallel_reduce(
        "millsim::displacement_check", range((n + block - 1) / block),
        KOKKOS_LAMBDA(const int b, int& any) {
          const int to = b * block + block < n ? b * block + block : n;
          if (moved_beyond(x.data(), x0.data(), b * block, to, allowed, rounding)) any = 1;  // not |=: Max starts from the smallest int
        },
        Kokkos::Max<int>(moved));
    return moved > 0;
  }
  Kokkos::parallel_reduce(
      "millsim::displacement_check", range(state.size()),
      KOKKOS_LAMBDA(const int i, int& any) {
        const Real x0x = x0(i, 0), x0y = x0(i, 1), x0z = x0(i, 2);
        const Real dx = x(i, 0) - x0x, dy = x(i, 1) - x0y, dz = x(i, 2) - x0z;
        const Real slack = allowed - rounding * (math::fabs(x0x) + math::fabs(x0y) + math::fabs(x0z));
        if (!(slack > 0) || !(dx * dx + dy * dy + dz * dz <= slack * slack)) any = 1;
      },
      Kokkos::Max<int>(moved));
  return moved > 0;  // Max's identity is the smallest int
}

int ContactSearch::rebuild(ParticleState& state)
{
  ++rebuilds_;
  const int n = static_cast<int>(state.size());
  const CellIndexer indexer(grid_);
  const auto x = state.position;

  // 1. A counting sort by cell: each particle's cell, the count of every
  //    cell, their running sum (cell_start(c) = end of cell c), then each
  //    particle placed by counting its cell's end down. Within a cell the
  //    atomics leave the order to the threads' timing, so each cell's few
  //    particles are then put back in index order: the order (and with it
  //    every later result) is by cell, then index, on any thread count or
  //    backend.
  const auto cell_of = in_scratch<int>(scratch_, static_cast<std::size_t>(n));
  const auto cell_start = cell_start_;
  const int cells = grid_.cell_count();
  Kokkos::deep_copy(cell_start, 0);
  int outside = 0;
  Kokkos::parallel_reduce(
      "millsim::cell_counts", range(n),
      KOKKOS_LAMBDA(const int i, int& count) {
        bool out = false;
        const int ix = indexer.axis(x(i, 0), indexer.lower0, indexer.nx, out);
        const int iy = indexer.axis(x(i, 1), indexer.lower1, indexer.ny, out);
        const int iz = indexer.axis(x(i, 2), indexer.lower2, indexer.nz, out);
        if (out) ++count;
        const int c = indexer.cell(ix, iy, iz);
        cell_of(i) = c;
        Kokkos::atomic_add(&cell_start(c), 1);
      },
      outside);
  Kokkos::parallel_scan(
      "millsim::cell_ends", Kokkos::RangePolicy<ExecutionSpace>(0, cells + 1), KOKKOS_LAMBDA(const int c, int& sum, const bool final) {
        sum += c < cells ? cell_start(c) : 0;
        if (final) cell_start(c) = sum;
      });
  const auto permutation = permutation_;
  Kokkos::parallel_for(
      "millsim::cell_scatter", range(n), KOKKOS_LAMBDA(const int i) {
        permutation(Kokkos::atomic_fetch_sub(&cell_start(cell_of(i)), 1) - 1) = i;
      });
  Kokkos::parallel_for(
      "millsim::cell_order", Kokkos::RangePolicy<ExecutionSpace>(0, cells), KOKKOS_LAMBDA(const int c) {
        const int first = cell_start(c), last = cell_start(c + 1);
        for (int k = first + 1; k < last; ++k) {  // insertion sort: a cell holds a few particles
          const int p = permutation(k);
          int m = k;
          for (; m > first && permutation(m - 1) > p; --m) permutation(m) = permutation(m - 1);
          permutation(m) = p;
        }
      });

  // 2. Reorder every per-particle field (the cells in the scratch are no
  //    longer needed).
  permute(state.position, scratch_, permutation);
  permute(state.velocity, scratch_, permutation);
  permute(state.angular_velocity, scratch_, permutation);
  permute(state.material, scratch_, permutation);
  permute(state.id, scratch_, permutation);

  // 3. Set aside the history of the pairs in contact (old order): a pair out
  //    of contact has a zero spring, so only these carry anything over.
  const NeighborList old = current_;
  // Their offsets go in the scratch, free from here until step 5 is done
  // (which puts the inverse permutation after them).
  const auto carried_offsets = in_scratch<int>(scratch_, static_cast<std::size_t>(n) + 1);
  int carried_total = 0;
  Kokkos::parallel_scan(
      "millsim::carried_offsets", Kokkos::RangePolicy<ExecutionSpace>(0, n + 1),
      KOKKOS_LAMBDA(const int i, int& sum, const bool final) {
        int c = 0;
        if (i < n)
          for (int o = old.offsets(i); o < old.offsets(i + 1); ++o) c += old.slots(o).touching() ? 1 : 0;
        if (final) carried_offsets(i) = sum;
        sum += c;
      },
      carried_total);
  // Held only for this rebuild: released when it returns, so its memory (one
  // slot per touching pair) is free again for what the run allocates between
  // rebuilds (a frame's blocks), and the two do not add up in the peak.
  const View<PairSlot*> carried(Kokkos::view_alloc(Kokkos::WithoutInitializing, "millsim::carried_history"),
                                static_cast<std::size_t>(carried_total));
  Kokkos::parallel_for(
      "millsim::carry_history", range(n), KOKKOS_LAMBDA(const int i) {
        int to = carried_offsets(i);
        for (int o = old.offsets(i); o < old.offsets(i + 1); ++o)
          if (old.slots(o).touching()) carried(to++) = old.slots(o);
      });

  // 4. Neighbour list: count, prefix sum, fill (over the old list's memory).
  const Real skin = skin_;
  // The counts go straight into the offsets (the old ones were used up in 3),
  // and the scan turns them into offsets in place.
  const auto counts = current_.offsets;
  const LaterNeighbours for_each_candidate{indexer, x, cell_start, skin};
  Kokkos::parallel_for(
      "millsim::neighbor_count", range(n), KOKKOS_LAMBDA(const int i) {
        int count = 0;
        for_each_candidate(i, [&](int, bool near) { count += near; });
        counts(i) = count;
      });
  int total = 0;
  Kokkos::parallel_scan(
      "millsim::neighbor_offsets", Kokkos::RangePolicy<ExecutionSpace>(0, n + 1),
      KOKKOS_LAMBDA(const int i, int& sum, const bool final) {
        const int c = i < n ? counts(i) : 0;
        if (final) counts(i) = sum;
        sum += c;
      },
      total);
  if (current_.slots.extent(0) < static_cast<std::size_t>(total)) {
    // Grow with 5% headroom so a slowly densifying bed does not reallocate on
    // every rebuild; the old slots are released first.
    const std::size_t slots = static_cast<std::size_t>(total * 1.05) + 16;
    current_.slots = View<PairSlot*>();
    current_.slots = View<PairSlot*>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "millsim::neighbor_slots"), slots);
  }
  current_.cell_start = cell_start_;
  current_.colouring.nx = grid_.dims[0];
  current_.colouring.ny = grid_.dims[1];
  current_.colouring.nz = grid_.dims[2];
  current_.colouring.layers = Kokkos::SpaceAccessibility<Kokkos::HostSpace, MemorySpace>::accessible;
  const NeighborList list = current_;
  Kokkos::parallel_for(
      "millsim::neighbor_fill", range(n), KOKKOS_LAMBDA(const int i) {
        // Every candidate is stored and only a near one kept (the next
        // overwrites a far one); a far one after the last near one would
        // spill into the next particle's slots, hence s < end.
        int s = list.offsets(i);
        const int end = list.offsets(i + 1);
        for_each_candidate(i, [&](int j, bool near) {
          if (s < end) list.slots(s) = PairSlot{{0, 0, 0}, static_cast<std::uint32_t>(j) << 1};
          s += near;
        });
      });

  // 5. The springs carried over, each to its pair's new slot: the pairs in
  //    contact are few (about one per particle or less), so they look up the
  //    new list, not every listed pair the old one. A pair was held under the
  //    lower of its two old indices with that owner's spring; negate it if
  //    the owner is now the other one. (A pair in contact at the last step is
  //    within the skin, so the new list has it.)
  const auto new_index = in_scratch<int>(scratch_, static_cast<std::size_t>(n), static_cast<std::size_t>(n) + 1);  // after the carried offsets
  Kokkos::parallel_for(
      "millsim::inverse_permutation", range(n), KOKKOS_LAMBDA(const int i) { new_index(permutation(i)) = i; });
  Kokkos::parallel_for(
      "millsim::restore_history", range(n), KOKKOS_LAMBDA(const int from) {
        for (int o = carried_offsets(from); o < carried_offsets(from + 1); ++o) {
          const PairSlot& before = carried(o);
          const int a = new_index(from), b = new_index(before.partner());
          const int owner = a < b ? a : b, partner = a < b ? b : a;
          const float sign = a < b ? 1.0f : -1.0f;
          for (int s = list.offsets(owner); s < list.offsets(owner + 1); ++s) {
            PairSlot& slot = list.slots(s);
            if (slot.partner() == partner) {
              for (int d = 0; d < 3; ++d) slot.spring[d] = sign * before.spring[d];
              slot.set_touching(true);
              break;
            }
          }
        }
      });

  // Between rebuilds the scratch holds the reference positions of the
  // displacement check.
  const auto x0 = reference_positions(scratch_);
  Kokkos::parallel_for(
      "millsim::reference_positions", range(n), KOKKOS_LAMBDA(const int i) {
        for (int d = 0; d < 3; ++d) x0(i, d) = static_cast<float>(x(i, d));
      });
  return outside;
}

}  // namespace millsim
