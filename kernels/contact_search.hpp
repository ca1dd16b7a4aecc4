#pragma once
// Contact detection: a uniform cell grid over the domain, particles sorted by
// cell (which also reorders them in memory for locality), and a full Verlet
// neighbour list with a skin, rebuilt when any particle has moved more than
// half the skin since the last build (then no pair can have come into contact
// unseen). Each pair is listed from both sides, so force kernels write only to
// their own particle: no atomics, and results independent of thread count.
// The tangential spring history of each listed pair survives rebuilds and
// reordering: it is carried by (particle id, partner id), looked up in the
// old list through the ids the particles had before the sort.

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

// Per-particle, per-slot neighbour data. Slot s of particle i is
// offsets(i) <= s < offsets(i+1).
struct NeighborList {
  View<int*> offsets;        // N + 1
  View<int*> partner;             // partner index in the current particle order
  View<Real* [3]> spring;          // tangential spring displacement, m
  View<std::uint8_t*> touching;    // 1 while the pair overlaps (set by the force kernel)
};

// History of each particle against each analytic wall; permuted with the particles.
struct WallHistory {
  View<Real** [3]> spring;  // [particle][wall], m
  View<int**> touching;     // [particle][wall]
};

class ContactSearch {
public:
  ContactSearch(const CellGrid& grid, Real skin, std::size_t particle_count);

  // True when some particle moved more than skin/2 since the last build.
  bool needs_rebuild(const ParticleState& state) const;

  // Sorts the particles by cell (permuting every field of `state` and the wall
  // history), rebuilds the neighbour list and carries the spring history over.
  // Returns the number of particles outside the grid (they make the run fail).
  int rebuild(ParticleState& state, WallHistory& walls);

  const NeighborList& list() const { return current_; }
  NeighborList& list() { return current_; }
  long long rebuild_count() const { return rebuilds_; }
  Real skin() const { return skin_; }

private:
  CellGrid grid_;
  Real skin_;
  long long rebuilds_ = 0;
  View<Real* [4]> reference_position_;
  View<std::uint64_t*> keys_;
  View<int*> permutation_;  // new index → old index
  View<int*> cell_start_;   // cell_count + 1
  NeighborList current_, previous_;
  // Scratch for permuting fields without allocating on each rebuild.
  View<Real* [3]> scratch_vector_;
  View<Real* [4]> scratch_position_;
  View<Real*> scratch_scalar_;
  View<int*> scratch_int_;
  View<int*> counts_;       // N + 1: neighbours per particle, then the offsets
  View<int*> previous_id_;  // ids in the order before the rebuild's sort, for the history transfer
};

}  // namespace millsim
