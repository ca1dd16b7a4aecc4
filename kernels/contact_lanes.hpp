#pragma once
// The bead–bead contact law over a batch of contacts at once, on host
// backends: the pair kernel's walk (contact_forces.cpp) writes the touching
// pairs it finds into a ContactLanes, their inputs are gathered from the
// state a full batch at a time, and evaluate_contact_lanes runs the law over
// all of them in one loop that the compiler vectorises (one contact per
// vector lane: 8 in an AVX-512 register).
//
// Why: in the peer scene a touching pair's law, evaluated inline by the walk,
// costs about 280 instructions with its branches, and the walk over the apart
// pairs only runs in its shadow (docs/performance.md, thirty-third session).
// In lanes the law is a few percent of the kernel's time, and the walk needs
// no branch on whether a pair touches (thirty-fourth session).
//
// The law is linear_contact's (kernels/laws/linear_contact.hpp), written
// without branches: every case is computed and the right one selected, which
// is what lets the loop be vectorised. Its results equal linear_contact's to
// round-off (tests/kernels/contact_lanes_test.cpp holds them together).

#include "contact_forces.hpp"
#include "laws/vector_math.hpp"

// 1 on a host pass, where the pair kernel uses lanes; a device pass (CUDA,
// HIP, SYCL) keeps the law inline, one thread per owner, where the hardware
// hides the latencies with other threads.
#if defined(__CUDA_ARCH__) || defined(__HIP_DEVICE_COMPILE__) || defined(__SYCL_DEVICE_ONLY__)
#define MILLSIM_CONTACT_LANES 0
#else
#define MILLSIM_CONTACT_LANES 1
#endif

namespace millsim {

struct ContactLanes {
  // A few dozen: the batch (about 10 kB) stays in the L1 cache between its
  // filling and its evaluation (32 measured best of 32, 64 and 128).
  static constexpr int capacity = 32;

  // Inputs, one array per quantity. d = x_i − x_j (m) and its square; reach
  // = r_i + r_j; mass (kg) and stiffness factor (N/m) of each bead, whose
  // series give m* and k_n as in the pair kernel; v_i − v_j (m/s); spins
  // (rad/s); the tangential spring (m), replaced by its new value; the
  // material pair's damping ratios, k_t/k_n and friction coefficients.
  alignas(64) Real dx[capacity], dy[capacity], dz[capacity], distance2[capacity], reach[capacity];
  alignas(64) Real radius_i[capacity], radius_j[capacity], mass_i[capacity], mass_j[capacity];
  alignas(64) Real stiffness_i[capacity], stiffness_j[capacity];
  alignas(64) Real dvx[capacity], dvy[capacity], dvz[capacity];
  alignas(64) Real wix[capacity], wiy[capacity], wiz[capacity], wjx[capacity], wjy[capacity], wjz[capacity];
  alignas(64) Real spring_x[capacity], spring_y[capacity], spring_z[capacity];
  alignas(64) Real normal_damping[capacity], stiffness_ratio[capacity], tangential_damping[capacity];
  alignas(64) Real sliding_friction[capacity], rolling_friction[capacity];

  // Results: the force on i (N; j gets its negative), the torques on i and on
  // j (N·m), v_c·n (m/s), the overlap (m), m* (kg) and the power into the
  // contact (W), as ContactResult and ContactGeometry have them.
  alignas(64) Real fx[capacity], fy[capacity], fz[capacity];
  alignas(64) Real tix[capacity], tiy[capacity], tiz[capacity], tjx[capacity], tjy[capacity], tjz[capacity];
  alignas(64) Real normal_velocity[capacity], overlap[capacity], effective_mass[capacity], absorbed_power[capacity];

  // Which pair each lane is: the owner, the partner and the list slot (the
  // pair kernel's; the law does not read them). Lanes [0, count) are used.
  int owner[capacity], partner[capacity], slot[capacity];
  int count = 0;

  // Lane k's inputs (the quantities above, in their order).
  void set(int k, const Vec3& d, Real d2, Real r_i, Real r_j, Real m_i, Real m_j, Real s_i, Real s_j, const Vec3& dv, const Vec3& w_i,
           const Vec3& w_j, const float spring[3], const MaterialPair& pair)
  {
    dx[k] = d.x;
    dy[k] = d.y;
    dz[k] = d.z;
    distance2[k] = d2;
    reach[k] = r_i + r_j;
    radius_i[k] = r_i;
    radius_j[k] = r_j;
    mass_i[k] = m_i;
    mass_j[k] = m_j;
    stiffness_i[k] = s_i;
    stiffness_j[k] = s_j;
    dvx[k] = dv.x;
    dvy[k] = dv.y;
    dvz[k] = dv.z;
    wix[k] = w_i.x;
    wiy[k] = w_i.y;
    wiz[k] = w_i.z;
    wjx[k] = w_j.x;
    wjy[k] = w_j.y;
    wjz[k] = w_j.z;
    spring_x[k] = spring[0];
    spring_y[k] = spring[1];
    spring_z[k] = spring[2];
    normal_damping[k] = pair.normal_damping_ratio;
    stiffness_ratio[k] = pair.tangential_stiffness_ratio;
    tangential_damping[k] = pair.tangential_damping_ratio;
    sliding_friction[k] = pair.sliding_friction;
    rolling_friction[k] = pair.rolling_friction;
  }
};

// The law for lanes [0, count) of `lanes`, time step dt (s): their results,
// and their springs replaced. Lanes from count up to the next multiple of 8
// are evaluated as well, from whatever they hold, and their results are not
// to be read; a ContactLanes made with `{}` holds zeros there until its lanes
// are first filled.
void evaluate_contact_lanes(ContactLanes& lanes, Real dt);

}  // namespace millsim
