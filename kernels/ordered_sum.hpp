#pragma once
// A sum over a range on a dynamic schedule whose result does not depend on
// which thread took which part. Kokkos' reduction adds each thread's share
// and then the shares, so on a dynamic schedule (threads take chunks as they
// finish) the grouping of a floating-point sum follows the threads' timing:
// the contacts' work of the same scene on the same threads differed in its
// last bits between two runs (summary.json's energy balance). Here, on a
// host backend, each index's sum is kept in a slot of its own and the slots
// are added in index order after the pass, so an index should be a
// sizeable piece of work (in the bead–bead kernel, a layer of cells: a few
// dozen a pass). On a GPU, Kokkos' reduction, whose order is set by the
// launch, not by timing.

#include "types.hpp"

#include <vector>

namespace millsim {

// body(q, Sums& acc) for q in [0, n), on a dynamic schedule; the sum of the
// accs, in order of q, into `result` (Sums: zero when value-initialised, +=).
template <class Sums, class Body>
void ordered_sum(const char* name, int n, const Body& body, Sums& result)
{
  if (!Kokkos::SpaceAccessibility<Kokkos::HostSpace, MemorySpace>::accessible) {
    Kokkos::parallel_reduce(name, balanced_range(static_cast<std::size_t>(n)), body, Kokkos::Sum<Sums>(result));
    return;
  }
  // Kept between calls (two a step in the bead–bead kernel): no allocation
  // once the largest n has been seen.
  thread_local std::vector<Sums> slots;
  slots.resize(static_cast<std::size_t>(n));
  Sums* const slot = slots.data();
  Kokkos::parallel_for(
      name, balanced_range(static_cast<std::size_t>(n)), KOKKOS_LAMBDA(const int q) {
        Sums acc{};
        body(q, acc);
        slot[q] = acc;
      });
  Kokkos::fence();
  Sums total{};
  for (int q = 0; q < n; ++q) total += slot[q];
  result = total;
}

}  // namespace millsim
