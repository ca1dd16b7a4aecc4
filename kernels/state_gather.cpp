#include "state_gather.hpp"

namespace millsim {

void rows_by_id(const View<const int*>& id, const View<int*>& row)
{
  Kokkos::parallel_for(
      "millsim::rows_by_id", range(id.extent(0)), KOKKOS_LAMBDA(const int i) { row(id(i)) = i; });
}

void gather_rows(const View<const Real**>& field, int first_column, const View<const int*>& row, std::size_t first, std::size_t count,
                 const View<Real**>& out)
{
  const int columns = static_cast<int>(out.extent(1));
  const int offset = static_cast<int>(first);
  Kokkos::parallel_for(
      "millsim::gather_rows", range(count), KOKKOS_LAMBDA(const int k) {
        for (int c = 0; c < columns; ++c) out(k, c) = field(row(offset + k), first_column + c);
      });
}

void gather_masses(const ParticleState& state, const View<const int*>& row, std::size_t first, std::size_t count, const View<Real**>& out)
{
  const ParticleMass mass(state);
  const int offset = static_cast<int>(first);
  Kokkos::parallel_for(
      "millsim::gather_masses", range(count), KOKKOS_LAMBDA(const int k) { out(k, 0) = mass(row(offset + k)); });
}

void gather_rows(const View<const int*>& field, const View<const int*>& row, std::size_t first, std::size_t count, const View<int*>& out)
{
  const int offset = static_cast<int>(first);
  Kokkos::parallel_for(
      "millsim::gather_rows", range(count), KOKKOS_LAMBDA(const int k) { out(k) = field(row(offset + k)); });
}

}  // namespace millsim
