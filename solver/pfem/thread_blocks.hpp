#pragma once
// The fluid's host loops on every OpenMP thread (on one where the build has
// no OpenMP), each thread over a contiguous block of [0, count).
//
// For element loops that sum into nodes (or matrix entries) this gives the
// serial result to the last bit at any thread count: the block is of the
// targets, every thread walks all elements in order and adds only into the
// targets it owns. Each target then receives its terms in the order of a
// one-thread loop over the elements, so no atomics, no colouring and no
// change of round-off (runs stay reproducible, and the Serial and OpenMP
// builds agree). An element whose nodes fall in two blocks is evaluated by
// both threads; with nodes and tetrahedra both in spatial order that is a
// thin seam.

#ifdef _OPENMP
#include <omp.h>
#endif

#include <array>
#include <cstddef>

namespace millsim::pfem {

struct ThreadBlock {
  int thread = 0, threads = 1;  // this thread's number, of how many
  int first = 0, last = 0;      // its block of [0, count)
  bool owns(int k) const { return k >= first && k < last; }
  bool owns_any(const std::array<int, 4>& t) const { return owns(t[0]) || owns(t[1]) || owns(t[2]) || owns(t[3]); }
};

// The number of threads for_each_thread_block runs on (at most).
inline int host_threads()
{
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

// body(const ThreadBlock&) on every thread; it must not throw (an exception
// cannot leave an OpenMP region). Below `parallel_from` items one thread
// does it all: a parallel region costs more than such a loop.
template <class Body>
void for_each_thread_block(std::size_t count, Body&& body, std::size_t parallel_from = 4096)
{
  const auto n = static_cast<long long>(count);
#ifdef _OPENMP
#pragma omp parallel if (count >= parallel_from)
  {
    const int threads = omp_get_num_threads(), thread = omp_get_thread_num();
    body(ThreadBlock{thread, threads, static_cast<int>(n * thread / threads), static_cast<int>(n * (thread + 1) / threads)});
  }
#else
  (void)parallel_from;
  body(ThreadBlock{0, 1, 0, static_cast<int>(n)});
#endif
}

}  // namespace millsim::pfem
