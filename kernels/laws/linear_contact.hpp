#pragma once
// The linear contact law of the paper (Sec. 3.1): spring f = k·δ and dashpot
// f = c·δ̇ in the normal direction, a linear tangential spring with history
// capped by Coulomb friction, and constant-torque rolling resistance.
//
// Conventions: n is the unit normal pointing from the partner (particle j or
// the wall) to particle i; δ > 0 is the overlap; the returned force acts on
// particle i (j gets its negative), and the torques on i and on j are both
// returned, so that one evaluation serves both particles of a pair. The contact ends when δ returns to zero, and the
// normal force is not clipped, so it can turn slightly attractive near the end
// of a damped contact; this is the case for which the closed forms of
// Kruggel-Emden et al. (2007) hold (VALIDATION.md §1), and what LAMMPS'
// gran/hooke/history and LIGGGHTS' hooke/stiffness do.
//
// The bead–bead kernel on host backends evaluates this same law in vector
// lanes (kernels/contact_lanes.cpp, each branch written as a selection): a
// change here is a change there, and tests/kernels/contact_lanes_test.cpp
// fails until both agree.

#include "vector_math.hpp"

namespace millsim {

struct ContactParameters {
  Real normal_stiffness;      // k_n, N/m
  Real normal_damping_ratio;  // ζ_n, fraction of critical damping 2√(k_n m*)
  Real tangential_stiffness;  // k_t, N/m
  Real tangential_damping_ratio;  // ζ_t, fraction of 2√(k_t m*)
  Real sliding_friction;      // μ_s
  Real rolling_friction;      // μ_r, torque μ_r·R*·F_n
};

struct ContactGeometry {
  Vec3 normal;               // n, unit, partner → i
  Real overlap;              // δ, m
  Real effective_mass;       // m*, kg
  Real radius_i, radius_j;   // contact-point lever arms, m (radius_j = 0 for a wall)
  Real inertia_i, inertia_j; // kg·m² (inertia_j = 0 for a wall, which does not turn)
};

// R* = r_i r_j/(r_i + r_j) and I* likewise; the particle's own value against
// a wall. Only rolling resistance needs them, so they are formed there.
KOKKOS_INLINE_FUNCTION Real series(Real a, Real b) { return b > 0 ? a * b / (a + b) : a; }

struct ContactResult {
  Vec3 force;              // on i, N
  Vec3 torque_i;           // on i, N·m (tangential force and rolling resistance)
  Vec3 torque_j;           // on the partner, N·m (meaningless for a wall)
  Real normal_force;       // signed magnitude k·δ + c·δ̇, N (negative: attractive)
  Real normal_velocity;    // v_c·n, m/s (negative while approaching)
  Vec3 tangential_velocity;  // sliding velocity of i's surface over the partner's, m/s (Archard wear)
  // Power the two bodies put into the contact, −(F·v_c + M_roll·ω_rel), W:
  // what the dashpots and friction dissipate plus the rate of change of the
  // springs' stored energy (the energy balance of a run).
  Real absorbed_power;
  bool sliding;            // the Coulomb limit was reached
};

// One evaluation of the law. `spring` is the tangential spring displacement
// (m, global frame) carried from step to step; it is rotated onto the current
// tangent plane, advanced by v_t·dt, and reset to the Coulomb limit when the
// contact slides (Cundall & Strack 1979).
KOKKOS_FORCEINLINE_FUNCTION ContactResult linear_contact(const ContactParameters& p, const ContactGeometry& g, const Vec3& v_i,
                                                    const Vec3& w_i, const Vec3& v_j, const Vec3& w_j, Real dt, Vec3& spring)
{
  const Vec3 n = g.normal;
  // Velocity of i's surface relative to j's surface at the contact point.
  const Vec3 v_contact = (v_i - v_j) - cross(g.radius_i * w_i + g.radius_j * w_j, n);
  const Real v_n = dot(v_contact, n);
  const Vec3 v_t = v_contact - v_n * n;

  // Normal: F = k δ + c δ̇ with δ̇ = −v_n.
  const Real c_n = 2 * p.normal_damping_ratio * math::sqrt(p.normal_stiffness * g.effective_mass);
  const Real f_n = p.normal_stiffness * g.overlap - c_n * v_n;

  // Tangential spring, kept in the tangent plane with its length preserved:
  // projected, ξ − (ξ·n)n has the squared length |ξ|²(1 − η) with
  // η = (ξ·n)²/|ξ|², so it is scaled by (1 − η)^(−1/2). η is about the square
  // of the normal's turn since the last step (1 m/s of sliding between beads of
  // 1.25 mm turns it by 2e-3 in a step of 2.75 µs: η ≈ 5e-6), and for η < 1e-4
  // the series 1 + η/2 + 3η²/8 + 5η³/16 leaves out less than 35η⁴/128 < 3e-17,
  // below double rounding: multiplications only, where √(|ξ|²/|ξ_t|²) puts a
  // division and a square root, one after the other, on the way to the
  // tangential force (docs/performance.md). 1/|ξ|² does not depend on n and
  // runs beside the normal's own square root.
  const Real old_length2 = dot(spring, spring);
  if (old_length2 > 0) {
    const Real along_n = dot(spring, n);
    spring = spring - along_n * n;
    const Real eta = along_n * along_n * (1 / old_length2);
    if (eta < Real(1e-4)) {
      spring = (1 + eta * (Real(0.5) + eta * (Real(0.375) + eta * Real(0.3125)))) * spring;
    } else {  // a large turn (or a spring so short that 1/|ξ|² overflows): the exact ratio
      const Real new_length2 = dot(spring, spring);
      if (new_length2 > 0) spring = math::sqrt(old_length2 / new_length2) * spring;
    }
  }
  spring = spring + dt * v_t;
  const Real c_t = p.tangential_damping_ratio > 0
                       ? 2 * p.tangential_damping_ratio * math::sqrt(p.tangential_stiffness * g.effective_mass)
                       : Real(0);
  Vec3 f_t = -p.tangential_stiffness * spring - c_t * v_t;
  const Real f_t_limit = p.sliding_friction * (f_n > 0 ? f_n : Real(0));
  const Real f_t_size2 = dot(f_t, f_t);
  bool sliding = false;
  if (f_t_size2 > f_t_limit * f_t_limit && f_t_size2 > negligible_square) {
    sliding = true;
    f_t = (f_t_limit * inverse_of_root(math::sqrt(f_t_size2), f_t_size2)) * f_t;
    // The spring that gives exactly the limiting force (LAMMPS' choice).
    spring = p.tangential_stiffness > 0 ? (-Real(1) / p.tangential_stiffness) * (f_t + c_t * v_t) : Vec3{0, 0, 0};
  }

  // Torques of the tangential force about the centres: the contact point is
  // at −r_i n from i and at +r_j n from j, which carries −f_t, so both are
  // −r·(n × f_t).
  const Vec3 n_cross_f_t = cross(n, f_t);
  Vec3 rolling{0, 0, 0};  // on i; j gets the opposite

  // Rolling resistance: constant torque μ_r R* |F_n| against the relative
  // rolling rotation, limited so that one step cannot reverse it (otherwise the
  // torque flips sign every step around ω_rel = 0).
  const Vec3 w_rel = w_i - w_j;
  if (p.rolling_friction > 0) {  // the square root only where it is needed
    const Vec3 w_roll = w_rel - dot(w_rel, n) * n;
    const Real w_roll_size2 = dot(w_roll, w_roll);
    if (w_roll_size2 > negligible_square) {
      const Real w_roll_size = math::sqrt(w_roll_size2);
      const Real inverse_size = inverse_of_root(w_roll_size, w_roll_size2);
      Real m_r = p.rolling_friction * series(g.radius_i, g.radius_j) * (f_n > 0 ? f_n : Real(0));
      const Real stop_impulse = series(g.inertia_i, g.inertia_j) * w_roll_size;  // I*·|ω_roll|, N·m·s
      if (m_r * dt > stop_impulse) m_r = stop_impulse / dt;
      rolling = (-m_r * inverse_size) * w_roll;
    }
  }

  ContactResult r;
  r.force = f_n * n + f_t;
  r.torque_i = rolling - g.radius_i * n_cross_f_t;
  r.torque_j = -rolling - g.radius_j * n_cross_f_t;
  r.normal_force = f_n;
  r.normal_velocity = v_n;
  r.tangential_velocity = v_t;
  r.absorbed_power = -(f_n * v_n + dot(f_t, v_t) + dot(rolling, w_rel));
  r.sliding = sliding;
  return r;
}

}  // namespace millsim
