#include "particle_growth.hpp"

namespace millsim {

void scale_particle_size(const ParticleState& state, Real factor, bool stiffness_with_radius)
{
  const auto x = state.position;
  const auto mass = state.mass;
  const auto stiffness = state.stiffness_factor;
  const Real f3 = factor * factor * factor, fs = stiffness_with_radius ? factor : Real(1);
  Kokkos::parallel_for(
      "millsim::scale_particle_size", range(state.size()), KOKKOS_LAMBDA(const int i) {
        x(i, 3) *= factor;
        mass(i) *= f3;
        stiffness(i) *= fs;
      });
}

}  // namespace millsim
