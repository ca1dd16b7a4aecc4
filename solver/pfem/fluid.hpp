#pragma once
// The grinding fluid's material (paper Table 1): density and the viscosity
// law, Newtonian (water) or Cross (the slurry, paper Eq. 13; Cross 1965):
//
//   μ(γ̇) = μ∞ + (μ0 − μ∞) / (1 + (λ·γ̇)^n),   γ̇ = √(2·D:D)
//
// With λ = 0 the law is Newtonian, μ = μ0.

#include <cmath>

namespace millsim::pfem {

struct Fluid {
  double density = 0;               // ρ, kg/m³
  double viscosity = 0;             // μ0, Pa·s (the Newtonian viscosity when time_constant = 0)
  double viscosity_infinity = 0;    // μ∞, Pa·s
  double time_constant = 0;         // λ, s
  double rate_index = 1;            // n

  static Fluid newtonian(double density, double viscosity) { return Fluid{density, viscosity, viscosity, 0.0, 1.0}; }
  static Fluid cross(double density, double zero_shear, double infinite_shear, double time_constant, double rate_index)
  {
    return Fluid{density, zero_shear, infinite_shear, time_constant, rate_index};
  }

  bool is_newtonian() const { return time_constant == 0; }

  // Pa·s at the shear rate γ̇ (1/s).
  double viscosity_at(double shear_rate) const
  {
    if (is_newtonian()) return viscosity;
    return viscosity_infinity + (viscosity - viscosity_infinity) / (1 + std::pow(time_constant * shear_rate, rate_index));
  }
};

}  // namespace millsim::pfem
