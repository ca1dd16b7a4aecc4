#pragma once
// Fields of the state in identifier order, a block of rows at a time: what
// writing a frame needs (the state is reordered by cell, the output is by
// id), without a full-size copy of any field on the host or the device.

#include "particle_state.hpp"

#include <cstddef>

namespace millsim {

// row(id(i)) = i: the row that holds each identifier (ids 0 .. n − 1, each
// once, as the state's are).
void rows_by_id(const View<const int*>& id, const View<int*>& row);

// The rows of ids first .. first + count − 1 (count ≤ out.extent(0)):
// out(k, c) = field(row(first + k), first_column + c) for c < out.extent(1).
void gather_rows(const View<const Real**>& field, int first_column, const View<const int*>& row, std::size_t first, std::size_t count,
                 const View<Real**>& out);
// out(k, 0) = the mass of the particle in row(first + k) (formed from its
// material and radius: SolidMaterial::mass).
void gather_masses(const ParticleState& state, const View<const int*>& row, std::size_t first, std::size_t count, const View<Real**>& out);
// out(k) = field(row(first + k)).
void gather_rows(const View<const int*>& field, const View<const int*>& row, std::size_t first, std::size_t count, const View<int*>& out);

}  // namespace millsim
