#include "motion_integration.hpp"
#include "packed_rows.hpp"

namespace millsim {

namespace {

// v += τ·(F/m + g), ω += τ·T/I for one particle (τ = ½Δt: a half kick).
// Spheres: the inertia tensor is isotropic, so Euler's equations reduce to
// dω/dt = T/I with no gyroscopic term.
struct Kick {
  View<Real* [4]> position;  // for the radius in column 3
  View<Real* [3]> velocity, angular_velocity, force, torque;
  ParticleMass mass;
  Real tau;  // s
  Real g[3];

  Kick(const ParticleState& state, const Vector3& gravity, Real duration)
      : position(state.position),
        velocity(state.velocity),
        angular_velocity(state.angular_velocity),
        force(state.force),
        torque(state.torque),
        mass(state),
        tau(duration),
        g{gravity[0], gravity[1], gravity[2]}
  {
  }

  // 1/m and 1/I of particle i.
  struct Inverses {
    Real mass, inertia;
  };
  KOKKOS_INLINE_FUNCTION Inverses inverses(const int i) const
  {
    const Real m = mass(i);
    return {Real(1) / m, Real(1) / sphere_inertia(m, position(i, 3))};
  }

  // Particle i's term of half_step_power_correction, |F|²/m + F·g + |T|²/I.
  KOKKOS_INLINE_FUNCTION Real power_term(const int i, const Inverses& inverse) const
  {
    Real f2 = 0, fg = 0, t2 = 0;
    for (int d = 0; d < 3; ++d) {
      f2 += force(i, d) * force(i, d);
      fg += force(i, d) * g[d];
      t2 += torque(i, d) * torque(i, d);
    }
    return f2 * inverse.mass + fg + t2 * inverse.inertia;
  }

  // The kick of particle i; returns its power term, from the forces it
  // applies (a caller that does not sum it leaves the compiler to drop it).
  KOKKOS_INLINE_FUNCTION Real operator()(const int i) const
  {
    const Inverses inverse = inverses(i);
    for (int d = 0; d < 3; ++d) {
      velocity(i, d) += tau * (force(i, d) * inverse.mass + g[d]);
      angular_velocity(i, d) += tau * torque(i, d) * inverse.inertia;
    }
    return power_term(i, inverse);
  }
};

// The kick of particles [from, to), with `drifting` the drift after it, and
// with `summing` the sum of their power terms (Kick::power_term), on rows that
// lie one after the other (rows of 4 doubles for the position and radius, of 3
// for the rest). The kick and drift are the operations of Kick::operator() and
// the drift, so the same bits. Through restrict pointers the compiler
// vectorises the loop (the densities gathered by material; the sum in vector
// lanes, by OpenMP's simd directive); through the Views, whose row stride is a
// runtime value, GCC 12 keeps it scalar, at about 15 cycles a particle: the
// peer scene's integration took 0.8 s in 2000 steps instead of 0.35 s
// (docs/performance.md).
template <bool drifting, bool summing>
KOKKOS_INLINE_FUNCTION Real kick_rows(Real* __restrict__ x, Real* __restrict__ v, Real* __restrict__ w, const Real* __restrict__ f,
                                      const Real* __restrict__ t, const int* __restrict__ material,
                                      const SolidMaterial* __restrict__ solids, const int from, const int to, const Real tau,
                                      const Real g0, const Real g1, const Real g2, const Real time_step)
{
  Real sum = 0;
  MILLSIM_SIMD_SUM(sum)
  for (int i = from; i < to; ++i) {
    const Real r = x[4 * i + 3];
    const Real m = solids[material[i]].mass(r);
    const Real inverse_mass = Real(1) / m, inverse_inertia = Real(1) / sphere_inertia(m, r);
    const Real fx = f[3 * i + 0], fy = f[3 * i + 1], fz = f[3 * i + 2];
    const Real tx = t[3 * i + 0], ty = t[3 * i + 1], tz = t[3 * i + 2];
    v[3 * i + 0] += tau * (fx * inverse_mass + g0);
    v[3 * i + 1] += tau * (fy * inverse_mass + g1);
    v[3 * i + 2] += tau * (fz * inverse_mass + g2);
    w[3 * i + 0] += tau * tx * inverse_inertia;
    w[3 * i + 1] += tau * ty * inverse_inertia;
    w[3 * i + 2] += tau * tz * inverse_inertia;
    if (drifting) {
      x[4 * i + 0] += time_step * v[3 * i + 0];
      x[4 * i + 1] += time_step * v[3 * i + 1];
      x[4 * i + 2] += time_step * v[3 * i + 2];
    }
    if (summing)
      sum += (fx * fx + fy * fy + fz * fz) * inverse_mass + (fx * g0 + fy * g1 + fz * g2) +
             (tx * tx + ty * ty + tz * tz) * inverse_inertia;
  }
  return sum;
}

// Particles a block of kick_rows: long runs for the vector loop, and many
// blocks for the threads to share.
constexpr int block_of_particles = 1024;

// kick_rows over block b of the n particles.
template <bool drifting, bool summing>
struct KickRows {
  Kick kick;
  Real time_step;
  int n;
  KOKKOS_INLINE_FUNCTION Real operator()(const int b) const
  {
    const int from = b * block_of_particles, to = from + block_of_particles < n ? from + block_of_particles : n;
    return kick_rows<drifting, summing>(kick.position.data(), kick.velocity.data(), kick.angular_velocity.data(), kick.force.data(),
                                        kick.torque.data(), kick.mass.material.data(), kick.mass.solids.data(), from, to, kick.tau,
                                        kick.g[0], kick.g[1], kick.g[2], time_step);
  }
};

// Whether the state's rows lie one after the other (packed_rows.hpp).
bool packed_state(const ParticleState& s)
{
  return packed_rows(s.position) && packed_rows(s.velocity) && packed_rows(s.angular_velocity) && packed_rows(s.force) &&
         packed_rows(s.torque);
}

// `kick` over the particles, with `drifting` the drift by time_step after it,
// and with `power_correction` the sum of the power terms in the same pass (one
// pass over the state fewer than summing apart): in blocks of particles
// through kick_rows where the rows are packed, else a particle at a time.
template <bool drifting>
void kick_pass(const char* name, const ParticleState& state, const Kick& kick, Real time_step, Real* power_correction)
{
  const int n = static_cast<int>(state.size());
  const auto position = state.position;
  const auto velocity = state.velocity;
  if (!packed_state(state)) {
    const auto body = KOKKOS_LAMBDA(const int i)
    {
      const Real term = kick(i);
      if (drifting)
        for (int d = 0; d < 3; ++d) position(i, d) += time_step * velocity(i, d);
      return term;
    };
    if (power_correction)
      Kokkos::parallel_reduce(name, range(n), KOKKOS_LAMBDA(const int i, Real& sum) { sum += body(i); }, *power_correction);
    else
      Kokkos::parallel_for(name, range(n), KOKKOS_LAMBDA(const int i) { body(i); });
    return;
  }
  const int blocks = (n + block_of_particles - 1) / block_of_particles;
  if (power_correction) {
    const KickRows<drifting, true> rows{kick, time_step, n};
    Kokkos::parallel_reduce(name, range(blocks), KOKKOS_LAMBDA(const int b, Real& sum) { sum += rows(b); }, *power_correction);
  } else {
    const KickRows<drifting, false> rows{kick, time_step, n};
    Kokkos::parallel_for(name, range(blocks), KOKKOS_LAMBDA(const int b) { rows(b); });
  }
}

}  // namespace

void half_kick(const ParticleState& state, const Vector3& gravity, Real time_step, Real* power_correction)
{
  const Kick kick(state, gravity, Real(0.5) * time_step);
  kick_pass<false>("millsim::half_kick", state, kick, 0, power_correction);
}

void kick_and_drift(const ParticleState& state, const Vector3& gravity, Real time_step, bool with_deferred_half_kick,
                    Real* power_correction)
{
  // Without the deferred kick, the same operations as half_kick followed by
  // drift, so the two paths give the same bits.
  const Kick kick(state, gravity, with_deferred_half_kick ? time_step : Real(0.5) * time_step);
  kick_pass<true>("millsim::kick_and_drift", state, kick, time_step, power_correction);
}

Real half_step_power_correction(const ParticleState& state, const Vector3& gravity)
{
  const Kick kick(state, gravity, 0);
  Real sum = 0;
  Kokkos::parallel_reduce(
      "millsim::half_step_power_correction", range(state.size()),
      KOKKOS_LAMBDA(const int i, Real& acc) { acc += kick.power_term(i, kick.inverses(i)); }, sum);
  return sum;
}

void drift(const ParticleState& state, Real time_step)
{
  const auto position = state.position;
  const auto velocity = state.velocity;
  Kokkos::parallel_for(
      "millsim::drift", range(state.size()), KOKKOS_LAMBDA(const int i) {
        for (int d = 0; d < 3; ++d) position(i, d) += time_step * velocity(i, d);
      });
}

void clear_forces(const ParticleState& state)
{
  Kokkos::deep_copy(state.force, Real(0));
  Kokkos::deep_copy(state.torque, Real(0));
}

}  // namespace millsim
