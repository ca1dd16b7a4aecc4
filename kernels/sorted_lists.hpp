#pragma once
// Lookups in the increasing index lists of the contact holders (the beads
// near a wall or a mesh), which hand their histories on through a rebuild.

#include "types.hpp"

namespace millsim {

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
