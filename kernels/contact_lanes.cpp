#include "contact_lanes.hpp"
#include "particle_state.hpp"  // sphere_inertia

#include <cmath>

// Built with -fno-math-errno -fno-trapping-math -fopenmp-simd (CMakeLists.txt):
// a square root that may set errno, or a division that may trap, is a side
// effect the vectoriser will not select away.

namespace millsim {

namespace {

// a where `use`, else b: written as a selection, which vectorises to a blend.
inline Real pick(bool use, Real a, Real b) { return use ? a : b; }

// Lane k of three component arrays.
inline void put(Real* x, Real* y, Real* z, int k, const Vec3& a)
{
  x[k] = a.x;
  y[k] = a.y;
  z[k] = a.z;
}

}  // namespace

void evaluate_contact_lanes(ContactLanes& c, Real dt)
{
  // The lanes up to the next multiple of 8 are evaluated too, and their
  // results not read: a whole vector costs less than the scalar remainder
  // that GCC leaves after the vector loop (a batch of 27 took three vectors
  // and three scalar passes of the law), and batches end short of 32 where
  // the next bead's slots might not fit (docs/performance.md, thirty-fourth
  // session).
  static_assert(ContactLanes::capacity % 8 == 0, "whole vectors of 8 lanes");
  const int count = (c.count + 7) & ~7;
#pragma omp simd
  for (int k = 0; k < count; ++k) {
    // Geometry, as the pair kernel forms it: n = d/|d| with 1/|d| = |d|·(1/d²),
    // m* and k_n the series of the two beads' masses and stiffness factors.
    const Real distance2 = c.distance2[k];
    const Real distance = std::sqrt(distance2);
    const Real inverse_distance = inverse_of_root(distance, distance2);
    const Vec3 n{inverse_distance * c.dx[k], inverse_distance * c.dy[k], inverse_distance * c.dz[k]};
    const Real overlap = c.reach[k] - distance;
    const Real m_i = c.mass_i[k], m_j = c.mass_j[k], s_i = c.stiffness_i[k], s_j = c.stiffness_j[k];
    const Real m_sum = m_i + m_j, s_sum = s_i + s_j;
    const Real inverse = 1 / (m_sum * s_sum);
    const Real effective_mass = m_i * m_j * s_sum * inverse;
    const Real k_n = s_i * s_j * m_sum * inverse;
    const Real r_i = c.radius_i[k], r_j = c.radius_j[k];
    const Vec3 w_i{c.wix[k], c.wiy[k], c.wiz[k]}, w_j{c.wjx[k], c.wjy[k], c.wjz[k]};

    // linear_contact from here on, each branch of it a selection.
    const Vec3 v_contact = Vec3{c.dvx[k], c.dvy[k], c.dvz[k]} - cross(r_i * w_i + r_j * w_j, n);
    const Real v_n = dot(v_contact, n);
    const Vec3 v_t = v_contact - v_n * n;
    const Real c_n = 2 * c.normal_damping[k] * std::sqrt(k_n * effective_mass);
    const Real f_n = k_n * overlap - c_n * v_n;

    // The spring turned onto the tangent plane with its length kept: the
    // series below η = 1e-4, the exact ratio above (linear_contact).
    Vec3 spring{c.spring_x[k], c.spring_y[k], c.spring_z[k]};
    const Real old_length2 = dot(spring, spring);
    const bool has_spring = old_length2 > 0;
    const Real along_n = dot(spring, n);
    const Vec3 projected = spring - along_n * n;
    const Real eta = along_n * along_n * (1 / pick(has_spring, old_length2, Real(1)));
    const Real series = 1 + eta * (Real(0.5) + eta * (Real(0.375) + eta * Real(0.3125)));
    const Real new_length2 = dot(projected, projected);
    const Real exact = pick(new_length2 > 0, std::sqrt(old_length2 / pick(new_length2 > 0, new_length2, Real(1))), Real(1));
    const Real scale = pick(eta < Real(1e-4), series, exact);
    spring = Vec3{pick(has_spring, scale * projected.x, spring.x), pick(has_spring, scale * projected.y, spring.y),
                  pick(has_spring, scale * projected.z, spring.z)};
    spring = spring + dt * v_t;

    const Real k_t = c.stiffness_ratio[k] * k_n;
    const Real zeta_t = c.tangential_damping[k];
    const Real c_t = pick(zeta_t > 0, 2 * zeta_t * std::sqrt(k_t * effective_mass), Real(0));
    Vec3 f_t = -k_t * spring - c_t * v_t;
    const Real f_t_limit = c.sliding_friction[k] * pick(f_n > 0, f_n, Real(0));
    const Real f_t_size2 = dot(f_t, f_t);
    const bool sliding = (f_t_size2 > f_t_limit * f_t_limit) & (f_t_size2 > negligible_square);
    const Real cap = f_t_limit * inverse_of_root(std::sqrt(f_t_size2), pick(sliding, f_t_size2, Real(1)));
    f_t = pick(sliding, cap, Real(1)) * f_t;
    const Vec3 reset = pick(k_t > 0, -Real(1) / pick(k_t > 0, k_t, Real(1)), Real(0)) * (f_t + c_t * v_t);
    spring = Vec3{pick(sliding, reset.x, spring.x), pick(sliding, reset.y, spring.y), pick(sliding, reset.z, spring.z)};

    const Vec3 n_cross_f_t = cross(n, f_t);
    // Rolling resistance (a pair: both radii and inertias are positive, so
    // R* and I* are the plain series).
    const Vec3 w_rel = w_i - w_j;
    const Vec3 w_roll = w_rel - dot(w_rel, n) * n;
    const Real w_roll_size2 = dot(w_roll, w_roll);
    const bool rolling_acts = (c.rolling_friction[k] > 0) & (w_roll_size2 > negligible_square);
    const Real w_roll_size = std::sqrt(w_roll_size2);
    const Real inverse_size = inverse_of_root(w_roll_size, pick(rolling_acts, w_roll_size2, Real(1)));
    const Real m_r_full = c.rolling_friction[k] * (r_i * r_j / (r_i + r_j)) * pick(f_n > 0, f_n, Real(0));
    const Real I_i = sphere_inertia(m_i, r_i), I_j = sphere_inertia(m_j, r_j);
    const Real stop_impulse = I_i * I_j / (I_i + I_j) * w_roll_size;
    const Real m_r = pick(m_r_full * dt > stop_impulse, stop_impulse / dt, m_r_full);
    const Vec3 rolling = pick(rolling_acts, -m_r * inverse_size, Real(0)) * w_roll;

    const Vec3 force = f_n * n + f_t;
    const Vec3 torque_i = rolling - r_i * n_cross_f_t;
    const Vec3 torque_j = -rolling - r_j * n_cross_f_t;
    put(c.fx, c.fy, c.fz, k, force);
    put(c.tix, c.tiy, c.tiz, k, torque_i);
    put(c.tjx, c.tjy, c.tjz, k, torque_j);
    put(c.spring_x, c.spring_y, c.spring_z, k, spring);
    c.normal_velocity[k] = v_n;
    c.overlap[k] = overlap;
    c.effective_mass[k] = effective_mass;
    c.absorbed_power[k] = -(f_n * v_n + dot(f_t, v_t) + dot(rolling, w_rel));
  }
}

}  // namespace millsim
