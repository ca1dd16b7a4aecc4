#include "particle_growth.hpp"

namespace millsim {

void scale_particle_size(const ParticleState& state, Real factor)
{
  const auto x = state.position;
  Kokkos::parallel_for(
      "millsim::scale_particle_size", range(state.size()), KOKKOS_LAMBDA(const int i) { x(i, 3) *= factor; });
}

}  // namespace millsim
