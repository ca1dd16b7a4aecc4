#pragma once
// Asking the memory system for rows of the state before a kernel reads them,
// on host backends only.
//
// Why: a sweep over particles sorted by cell reads its owners' rows in order,
// which the hardware's stream prefetcher follows, but a touching partner's
// rows lie up to a z layer of cells ahead (the half stencil's next layer),
// and the beads near a mesh are scattered over the index range. A profile of
// the full-size dry HIG5 put 29% of the pair kernel's samples on the loads of
// a partner's velocity, spin, force and torque rows (docs/performance.md). A
// GPU hides that latency with other warps: there this compiles to nothing.

#include "types.hpp"

#include <cstddef>
#include <type_traits>

// 1 where the compiler can ask (GCC and Clang on a host pass), 0 otherwise: a
// kernel tests it before loading what only decides what to ask for.
#if defined(__GNUC__) && !defined(__CUDA_ARCH__) && !defined(__HIP_DEVICE_COMPILE__) && !defined(__SYCL_DEVICE_ONLY__)
#define MILLSIM_PREFETCH 1
#else
#define MILLSIM_PREFETCH 0
#endif

namespace millsim {

enum class PrefetchFor { reading, writing };

#if MILLSIM_PREFETCH
// One cache line. On x86 as an instruction the compiler must keep: GCC 12
// deleted the loop of __builtin_prefetch calls below as a loop without side
// effects (prefetch_rows compiled to nothing). Elsewhere the builtin, which a
// compiler may treat the same way.
template <PrefetchFor use>
inline void prefetch_line(const char* at)
{
#if defined(__x86_64__)
#if defined(__PRFCHW__)
  if constexpr (use == PrefetchFor::writing) {
    asm volatile("prefetchw %0" : : "m"(*at));
    return;
  }
#endif
  asm volatile("prefetcht0 %0" : : "m"(*at));
#else
  __builtin_prefetch(at, use == PrefetchFor::writing ? 1 : 0);
#endif
}
#endif

// Rows [from, to) of a rank-2 view with contiguous rows (LayoutRight), one
// cache line at a time. Changes no value: results are the same with or
// without it.
template <PrefetchFor use, class ViewType>
KOKKOS_INLINE_FUNCTION void prefetch_rows(const ViewType& v, int from, int to)
{
  (void)v;
  (void)from;
  (void)to;
#if MILLSIM_PREFETCH
  // Rows are contiguous only in LayoutRight (the host backends' layout; a
  // CUDA build's host pass sees LayoutLeft views and asks for nothing).
  if constexpr (std::is_same<typename ViewType::array_layout, Kokkos::LayoutRight>::value) {
    if (from >= to) return;
    const char* at = reinterpret_cast<const char*>(v.data() + static_cast<std::size_t>(from) * v.extent(1));
    const char* end = reinterpret_cast<const char*>(v.data() + static_cast<std::size_t>(to) * v.extent(1));
    for (; at < end; at += 64) prefetch_line<use>(at);
  }
#endif
}

// Entry k of a rank-1 view, if it has one: its cache line. Changes no value.
template <PrefetchFor use, class ViewType>
KOKKOS_INLINE_FUNCTION void prefetch_entry(const ViewType& v, std::size_t k)
{
  (void)v;
  (void)k;
#if MILLSIM_PREFETCH
  if (k < v.extent(0)) prefetch_line<use>(reinterpret_cast<const char*>(v.data() + k));
#endif
}

}  // namespace millsim
