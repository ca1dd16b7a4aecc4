#pragma once
// Rows of a rank-2 View (a particle's position and radius, its velocity, ...)
// through a plain pointer with the row width as a constant stride, where the
// rows lie one after the other (host layouts). A Kokkos 3.4 View of
// rank 2 keeps its row stride as a runtime value: each access multiplies by
// it, a kernel keeps one register (or a stack reload) per view for it, and
// GCC does not vectorise a loop over particles through it. Device layouts
// (column-major) keep their Views. docs/performance.md has what each use saves.

#include "types.hpp"

#include <cstddef>
#include <stdexcept>
#include <type_traits>

// Before a loop over particles whose iterations are independent, with a sum
// `var` over them: OpenMP's simd directive, which lets the compiler add the
// sum in vector lanes (it keeps a plain floating-point sum in order
// otherwise), where a host compiler with OpenMP reads it.
#define MILLSIM_PRAGMA(text) _Pragma(#text)
#if defined(_OPENMP) && !defined(__CUDA_ARCH__)
#define MILLSIM_SIMD_SUM(var) MILLSIM_PRAGMA(omp simd reduction(+ : var))
#else
#define MILLSIM_SIMD_SUM(var)
#endif

namespace millsim {

// Whether `rows` lies row after row, with no padding.
template <class Rows>
bool packed_rows(const Rows& rows)
{
  return std::is_same<typename Rows::array_layout, Kokkos::LayoutRight>::value &&
         rows.stride_0() == static_cast<std::size_t>(rows.extent(1));
}

// A packed View's rows, indexed as the View is: rows(i, d). The row's offset
// is formed in pointer width, so that a row's components are one address
// plus constant displacements (in int, each was sign-extended on its own:
// three instructions more per listed pair in the pair kernel's walk).
template <class T, int width>
struct PackedRows {
  T* rows;
  using array_layout = Kokkos::LayoutRight;
  KOKKOS_INLINE_FUNCTION T& operator()(const int i, const int d) const { return rows[static_cast<std::ptrdiff_t>(i) * width + d]; }
  KOKKOS_INLINE_FUNCTION T* data() const { return rows; }
  KOKKOS_INLINE_FUNCTION static constexpr std::size_t extent(int) { return width; }
};

// What a kernel indexes a field of rows through: PackedRows on host layouts,
// the View itself elsewhere. The host state is allocated unpadded, so the
// check below holds unless that changes.
template <class T, int width>
auto rows_of(const View<T* [width]>& view)
{
  if constexpr (std::is_same<typename View<T* [width]>::array_layout, Kokkos::LayoutRight>::value) {
    if (!packed_rows(view)) throw std::logic_error(std::string("padded rows in ") + view.label());
    return PackedRows<T, width>{view.data()};
  } else {
    return view;
  }
}

}  // namespace millsim
