#pragma once
// The linear (P1) tetrahedron of the PFEM (paper Sec. 3.2.3: four-noded
// tetrahedra for velocity and pressure): volume and the constant gradients
// of its four shape functions.

#include <Eigen/Dense>

#include <array>
#include <cmath>

namespace millsim::pfem {

struct P1Tetrahedron {
  double volume;                         // m³, positive for a positively oriented tetrahedron
  Eigen::Matrix<double, 4, 3> gradient;  // row a: ∇N_a, 1/m (N_a = 1 at node a, 0 at the others)
};

// With J = [x1 − x0, x2 − x0, x3 − x0], the reference coordinates are
// ξ = J⁻¹(x − x0), N_1..3 = ξ_1..3 and N_0 = 1 − Σξ, so ∇N_1..3 are the rows
// of J⁻¹ and ∇N_0 = −Σ of them; V = det J / 6.
inline P1Tetrahedron p1_tetrahedron(const std::array<Eigen::Vector3d, 4>& x)
{
  Eigen::Matrix3d jacobian;
  jacobian << x[1] - x[0], x[2] - x[0], x[3] - x[0];
  P1Tetrahedron t;
  t.volume = jacobian.determinant() / 6;
  const Eigen::Matrix3d inverse = jacobian.inverse();
  t.gradient.row(1) = inverse.row(0);
  t.gradient.row(2) = inverse.row(1);
  t.gradient.row(3) = inverse.row(2);
  t.gradient.row(0) = -(inverse.row(0) + inverse.row(1) + inverse.row(2));
  return t;
}

// G_ij = ∂u_i/∂x_j of the P1 field with nodal values u on the tetrahedron.
inline Eigen::Matrix3d p1_gradient(const P1Tetrahedron& element, const std::array<Eigen::Vector3d, 4>& u)
{
  Eigen::Matrix<double, 4, 3> values;
  for (int b = 0; b < 4; ++b) values.row(b) = u[static_cast<std::size_t>(b)].transpose();
  return values.transpose() * element.gradient;
}

// γ̇ = √(2·D:D), D = (G + Gᵀ)/2 (paper Eq. 13's shear rate) of a velocity gradient G.
inline double shear_rate_of(const Eigen::Matrix3d& velocity_gradient)
{
  return std::sqrt(0.5 * (velocity_gradient + velocity_gradient.transpose()).squaredNorm());
}

}  // namespace millsim::pfem
