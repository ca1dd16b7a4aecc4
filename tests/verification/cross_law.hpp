#pragma once
// The Cross law (paper Eq. 13), written out for the tests rather than taken
// from Fluid, so that the references they build from it do not share the
// code's viscosity function; the shear rate at a given shear stress
// τ = μ(γ̇)·γ̇ is found by bisection on the rising branch (for n > 1 the
// stress peaks at (λ·γ̇)^n = 1/(n − 1) and falls after it).

#include <cmath>
#include <stdexcept>

namespace millsim::testing {

struct CrossLaw {
  double mu0, mu_inf, lambda, n;
  double stress(double rate) const { return (mu_inf + (mu0 - mu_inf) / (1 + std::pow(lambda * rate, n))) * rate; }
  // The rising branch's largest rate: the stress peak for n > 1.
  double peak_rate() const { return n > 1 ? std::pow(1 / (n - 1), 1 / n) / lambda : INFINITY; }
  double rate_at(double tau) const
  {
    double high = n > 1 ? peak_rate() : 1.0;
    if (n <= 1)
      while (stress(high) < tau) high *= 2;
    if (stress(high) < tau) throw std::invalid_argument("stress above the Cross law's peak");
    double low = 0;
    for (int it = 0; it < 80; ++it) {  // 2^-80: below round-off
      const double mid = 0.5 * (low + high);
      (stress(mid) < tau ? low : high) = mid;
    }
    return 0.5 * (low + high);
  }
};

}  // namespace millsim::testing
