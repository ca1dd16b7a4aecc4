#pragma once
// Contact detection: a uniform cell grid over the domain, particles sorted by
// cell (which also reorders them in memory for locality), and a half Verlet
// neighbour list with a skin, rebuilt when any particle has moved more than
// half the skin since the last build (then no pair can have come into contact
// unseen). Each pair is listed once, under its lower index (its "owner"), so
// a force kernel evaluates it once and adds to both particles (Newton's third
// law). Races are avoided without atomics by colouring the cells (see
// CellColouring): the sums then have one fixed order on any thread count or
// backend. The tangential spring history of each listed pair survives
// rebuilds and reordering: it is looked up in the old list through the
// indices the two particles had before the sort, and negated when the pair's
// owner changes.

#include "particle_state.hpp"

#include <cstdint>

namespace millsim {

struct CellGrid {
  Real lower[3];   // m, the domain's lower corner
  Real cell_size;  // m, at least the largest contact distance 2·r_max + skin
  int dims[3];
  int cell_count() const { return dims[0] * dims[1] * dims[2]; }
};

// Cells at least min_cell_size wide, enlarged where needed so that there are
// at most max(8 per particle, 32768) of them: a sparse scene in a large domain
// must not allocate a huge empty grid.
CellGrid make_cell_grid(const Real lower[3], const Real upper[3], Real min_cell_size, std::size_t particle_count);

// Work units of a force sweep over a half list, in colour classes such that
// two units of one class never write to the same particle; classes run one
// after the other, the units of a class in parallel, each unit sequentially.
// A cell's particles own pairs with partners in the cell itself and in the 13
// neighbouring cells that come later in the order x fastest, then y, then z
// (dz = 1 with any dx, dy; dz = 0, dy = 1 with any dx; dz = dy = 0, dx = 1).
// Two schemes:
//  - layers (host backends): a unit is one z layer of cells, which writes to
//    itself and the next layer; even layers, then odd ones. Each thread
//    streams through contiguous memory, and the particle data are swept twice
//    per step.
//  - cells (device backends, which need many more parallel units): a unit is
//    one cell, in 18 classes (x mod 3, y mod 3, z mod 2): the write set spans
//    2 cells in z and 3 in x and y.
// The scheme depends on the backend's kind only, never on the thread count,
// so the order of every sum, and with it every result, is the same on any
// number of threads.
struct CellColouring {
  int nx = 0, ny = 0, nz = 0;
  bool layers = true;

  int colours() const { return layers ? 2 : 18; }
  // Number of units of class k.
  int size(int k) const
  {
    if (layers) return count(nz, k, 2);
    return count(nx, k % 3, 3) * count(ny, (k / 3) % 3, 3) * count(nz, k / 9, 2);
  }
  // The cells [first, last) of the q-th unit (0 <= q < size(k)) of class k,
  // as linear cell indices.
  KOKKOS_INLINE_FUNCTION void unit(int k, int q, int& first, int& last) const
  {
    if (layers) {
      first = (k + 2 * q) * nx * ny;
      last = first + nx * ny;
      return;
    }
    const int ax = k % 3, ay = (k / 3) % 3, az = k / 9;
    const int mx = count(nx, ax, 3), my = count(ny, ay, 3);
    const int cx = ax + 3 * (q % mx), cy = ay + 3 * ((q / mx) % my), cz = az + 2 * (q / (mx * my));
    first = cx + nx * (cy + ny * cz);
    last = first + 1;
  }

private:
  KOKKOS_INLINE_FUNCTION static int count(int n, int first, int stride) { return n > first ? (n - first + stride - 1) / stride : 0; }
};

// One listed pair, 16 bytes, so that the force kernel reads a particle's
// pairs as one contiguous stream (history included: a separate spring array
// would cost a cache miss per contact). The spring is stored in single
// precision: it is at most μ·F_n/k_t long (1e-6 to 1e-4 m here) and acts only
// through k_t·ξ, so 24 bits (6e-8 relative) are far below any tolerance of
// the tangential verification; every operation on it is in double.
struct PairSlot {
  float spring[3];     // tangential spring displacement of the owner against the partner, m
  std::uint32_t link;  // partner index << 1 | touching (1 while the pair overlaps)

  KOKKOS_INLINE_FUNCTION int partner() const { return static_cast<int>(link >> 1); }
  KOKKOS_INLINE_FUNCTION bool touching() const { return (link & 1u) != 0; }
  KOKKOS_INLINE_FUNCTION void set_touching(bool on) { link = (link & ~1u) | (on ? 1u : 0u); }
};

// Half neighbour list: slot s of particle i, offsets(i) <= s < offsets(i+1),
// holds a partner j > i. Particles are sorted by cell; cell c holds particles
// cell_start(c) .. cell_start(c+1)-1.
struct NeighborList {
  View<int*> offsets;      // N + 1
  View<PairSlot*> slots;   // partner index in the current particle order, history
  View<int*> cell_start;   // cell_count + 1
  CellColouring colouring;
};

class ContactSearch {
public:
  ContactSearch(const CellGrid& grid, Real skin, std::size_t particle_count);

  // True when some particle moved more than skin/2 − growth since the last
  // build, where `growth` (m) is how much the largest radius has grown since
  // then (particles growing after insertion use up the skin too: a pair's
  // gap closes by both displacements and both growths).
  bool needs_rebuild(const ParticleState& state, Real growth = 0) const;

  // Sorts the particles by cell (permuting every field of `state` except
  // force and torque, which the contact forces after every rebuild set
  // anew), rebuilds the neighbour list and carries the spring history over. The list's
  // cell_start and colouring describe the new order. Returns the number of
  // particles outside the grid (they make the run fail).
  int rebuild(ParticleState& state);

  // New index → index before the last rebuild's sort.
  const View<int*>& permutation() const { return permutation_; }

  const NeighborList& list() const { return current_; }
  NeighborList& list() { return current_; }
  long long rebuild_count() const { return rebuilds_; }
  Real skin() const { return skin_; }

private:
  CellGrid grid_;
  Real skin_;
  long long rebuilds_ = 0;
  View<int*> permutation_;  // new index → old index
  View<int*> cell_start_;   // cell_count + 1
  NeighborList current_;
  // 16 bytes per particle: within a rebuild first each particle's cell for
  // the sort, then each field, 16 bytes of it at a time, on its way to the
  // new order, then the offsets of the histories carried over (those of the
  // pairs in contact, set aside in the old order while the old list is
  // overwritten, in an array that lives only for the rebuild) and the
  // inverse of the permutation; between rebuilds the positions
  // at the last build in single precision, for the displacement check (which
  // allows for their rounding).
  View<Real* [2]> scratch_;
};

}  // namespace millsim
