#pragma once
// Pieces shared by the contact kernels (contact_forces.cpp, mesh_contact.cpp):
// the reduction that records the deepest contact, row access to the state's
// rank-2 views, and the law's parameters for a material pair.

#include "contact_forces.hpp"

namespace millsim {
namespace contact_detail {

struct ContactSums {
  Real max_ratio;
  int worst;
  long long touching;
  Real work;  // J, absorbed by the contacts this step
  KOKKOS_INLINE_FUNCTION ContactSums() : max_ratio(0), worst(-1), touching(0), work(0) {}
  // One contact with overlap δ (m), r_min the smaller radius (m), in which
  // `particle` takes part, absorbing `absorbed` J this step; the ratio δ/r_min
  // is divided out only for a new deepest contact.
  KOKKOS_INLINE_FUNCTION void record_overlap(Real overlap, Real r_min, int particle, Real absorbed)
  {
    touching += 1;
    work += absorbed;
    if (overlap > max_ratio * r_min) {
      max_ratio = overlap / r_min;
      worst = particle;
    }
  }
  template <class Into, class From>
  KOKKOS_INLINE_FUNCTION static void accumulate(Into& into, const From& from)
  {
    if (from.max_ratio > into.max_ratio || (from.max_ratio == into.max_ratio && from.worst > into.worst)) {
      into.max_ratio = from.max_ratio;
      into.worst = from.worst;
    }
    into.touching += from.touching;
    into.work += from.work;
  }
  KOKKOS_INLINE_FUNCTION ContactSums& operator+=(const ContactSums& o)
  {
    accumulate(*this, o);
    return *this;
  }
#if MILLSIM_KOKKOS_VOLATILE_JOIN
  KOKKOS_INLINE_FUNCTION void operator+=(const volatile ContactSums& o) volatile { accumulate(*this, o); }
#endif
};

template <class ViewType>
KOKKOS_INLINE_FUNCTION Vec3 row(const ViewType& v, int i)
{
  return {v(i, 0), v(i, 1), v(i, 2)};
}

template <class ViewType>
KOKKOS_INLINE_FUNCTION void add_to_row(const ViewType& v, int i, const Vec3& a)
{
  v(i, 0) += a.x;
  v(i, 1) += a.y;
  v(i, 2) += a.z;
}

KOKKOS_INLINE_FUNCTION ContactParameters law_parameters(const MaterialPair& m, Real normal_stiffness)
{
  return {normal_stiffness, m.normal_damping_ratio, m.tangential_stiffness_ratio * normal_stiffness, m.tangential_damping_ratio,
          m.sliding_friction, m.rolling_friction};
}

}  // namespace contact_detail
}  // namespace millsim

namespace Kokkos {
template <>
struct reduction_identity<millsim::contact_detail::ContactSums> {
  KOKKOS_FORCEINLINE_FUNCTION static millsim::contact_detail::ContactSums sum() { return millsim::contact_detail::ContactSums(); }
};
}  // namespace Kokkos

