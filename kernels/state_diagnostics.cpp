#include "state_diagnostics.hpp"

namespace millsim {

namespace {

// Reduction value for one pass over the particles: Kokkos reduces a struct
// through join/init, so all totals come from a single kernel.
struct TotalsSum {
  Real kinetic, rotational, potential, px, py, pz, max_speed;
  KOKKOS_INLINE_FUNCTION TotalsSum() : kinetic(0), rotational(0), potential(0), px(0), py(0), pz(0), max_speed(0) {}

  template <class Into, class From>
  KOKKOS_INLINE_FUNCTION static void accumulate(Into& into, const From& from)
  {
    into.kinetic += from.kinetic;
    into.rotational += from.rotational;
    into.potential += from.potential;
    into.px += from.px;
    into.py += from.py;
    into.pz += from.pz;
    into.max_speed = into.max_speed > from.max_speed ? into.max_speed : from.max_speed;
  }
  KOKKOS_INLINE_FUNCTION TotalsSum& operator+=(const TotalsSum& o)
  {
    accumulate(*this, o);
    return *this;
  }
#if MILLSIM_KOKKOS_VOLATILE_JOIN
  KOKKOS_INLINE_FUNCTION void operator+=(const volatile TotalsSum& o) volatile { accumulate(*this, o); }
#endif
};

}  // namespace
}  // namespace millsim

namespace Kokkos {
template <>
struct reduction_identity<millsim::TotalsSum> {
  KOKKOS_FORCEINLINE_FUNCTION static millsim::TotalsSum sum() { return millsim::TotalsSum(); }
};
}  // namespace Kokkos

namespace millsim {

ParticleTotals particle_totals(const ParticleState& state, const Vector3& gravity)
{
  const Real gx = gravity[0], gy = gravity[1], gz = gravity[2];
  const auto position = state.position;
  const auto velocity = state.velocity;
  const auto angular_velocity = state.angular_velocity;
  const ParticleMass mass(state);
  TotalsSum sum;
  Kokkos::parallel_reduce(
      "millsim::particle_totals", range(state.size()),
      KOKKOS_LAMBDA(const int i, TotalsSum& acc) {
        const Real m = mass(i);
        const Real v2 = velocity(i, 0) * velocity(i, 0) + velocity(i, 1) * velocity(i, 1) + velocity(i, 2) * velocity(i, 2);
        const Real w2 = angular_velocity(i, 0) * angular_velocity(i, 0) + angular_velocity(i, 1) * angular_velocity(i, 1) +
                        angular_velocity(i, 2) * angular_velocity(i, 2);
        acc.kinetic += Real(0.5) * m * v2;
        acc.rotational += Real(0.5) * sphere_inertia(m, position(i, 3)) * w2;
        acc.potential -= m * (gx * position(i, 0) + gy * position(i, 1) + gz * position(i, 2));
        acc.px += m * velocity(i, 0);
        acc.py += m * velocity(i, 1);
        acc.pz += m * velocity(i, 2);
        const Real speed = math::sqrt(v2);
        if (speed > acc.max_speed) acc.max_speed = speed;
      },
      Kokkos::Sum<TotalsSum>(sum));
  ParticleTotals totals;
  totals.translational_kinetic_energy = sum.kinetic;
  totals.rotational_kinetic_energy = sum.rotational;
  totals.potential_energy = sum.potential;
  totals.momentum = {sum.px, sum.py, sum.pz};
  totals.max_speed = sum.max_speed;
  return totals;
}

int first_non_finite_particle(const ParticleState& state)
{
  const auto position = state.position;
  const auto velocity = state.velocity;
  // Min's identity is the largest int, which stays when every value is finite.
  int first = 0;
  Kokkos::parallel_reduce(
      "millsim::first_non_finite_particle", range(state.size()),
      KOKKOS_LAMBDA(const int i, int& lowest) {
        bool finite = true;
        for (int d = 0; d < 3; ++d) finite = finite && math::isfinite(position(i, d)) && math::isfinite(velocity(i, d));
        if (!finite && i < lowest) lowest = i;
      },
      Kokkos::Min<int>(first));
  return first < static_cast<int>(state.size()) ? first : -1;
}

}  // namespace millsim

namespace millsim {

int first_particle_faster_than(const ParticleState& state, Real speed_limit)
{
  const auto velocity = state.velocity;
  const Real limit2 = speed_limit * speed_limit;
  int first = 0;
  Kokkos::parallel_reduce(
      "millsim::first_particle_faster_than", range(state.size()),
      KOKKOS_LAMBDA(const int i, int& lowest) {
        const Real v2 = velocity(i, 0) * velocity(i, 0) + velocity(i, 1) * velocity(i, 1) + velocity(i, 2) * velocity(i, 2);
        if (v2 > limit2 && i < lowest) lowest = i;
      },
      Kokkos::Min<int>(first));
  return first < static_cast<int>(state.size()) ? first : -1;
}

}  // namespace millsim
