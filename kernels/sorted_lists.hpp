#pragma once
// The increasing index lists of the contact holders (the beads near a wall
// or a mesh), which hand their histories on through a rebuild: their storage
// and the lookup in them.

#include "types.hpp"

#include <string>

namespace millsim {

// Grows `view` (rank 1, or rank 1 with fixed further extents) to hold at least
// `count` rows, with nothing kept: released before the larger one is
// allocated, with 20% headroom so that a bed settling against the walls does
// not reallocate at every rebuild.
template <class ViewType>
void reserve_rows(ViewType& view, std::size_t count, const std::string& label)
{
  if (view.extent(0) >= count) return;
  view = ViewType();
  view = ViewType(Kokkos::view_alloc(Kokkos::WithoutInitializing, label), static_cast<std::size_t>(count * 1.2) + 16);
}

// The first position p < count with sorted(p) >= value, or count: where
// `value` sits in the increasing list sorted(0 .. count − 1) if it is there.
KOKKOS_INLINE_FUNCTION int first_not_below(const View<int*>& sorted, int count, int value)
{
  int lo = 0, hi = count;
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (sorted(mid) < value)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

}  // namespace millsim
