// Chung & Ooi test 4 over the whole range of impact angles, 5°–85°: what the
// linear law with a tangential spring (k_t = 2/7·k_n) gives, including the
// sticking regime below 32.5° that the verification test does not compare.
// Prints a Markdown table; the numbers are in docs/verification.md.

#include "tests/verification/impact.hpp"

#include <cstdio>

int main()
{
  millsim::initialize_kokkos(1);
  {
    using namespace millsim::testing;
    const double mu = chung_ooi_friction, e = chung_ooi_restitution, R = chung_ooi_radius;
    std::printf("| θ (°) | e_t | rigid-body e_t | ω' (rad/s) | rigid-body ω' | Chung & Ooi measured e_t |\n|---|---|---|---|---|---|\n");
    const double measured[] = {0.95, 0.69, 0.62, 0.62, 0.63};
    for (int degrees = 5; degrees <= 85; degrees += 5) {
      const double theta = degrees * M_PI / 180;
      const ImpactSetup s = chung_ooi_oblique_impact(theta, damping_ratio_for(e));
      const ImpactMeasurement r = measure_impact(s);
      const double v_n = 3.9 * std::cos(theta), v_t = 3.9 * std::sin(theta);
      const bool sliding = std::tan(theta) >= 3.5 * mu * (1 + e);
      const double e_t = sliding ? 1 - mu * (1 + e) / std::tan(theta) : 5.0 / 7.0;
      const double spin = sliding ? 2.5 * mu * (1 + e) * v_n / R : 5.0 / 7.0 * v_t / R;
      char reference[16] = "";
      if (degrees <= 25) std::snprintf(reference, sizeof reference, "%.2f", measured[degrees / 5 - 1]);
      std::printf("| %d | %.3f | %.3f | %.0f | %.0f | %s |\n", degrees, r.velocity_after.x / v_t, e_t, r.spin_after.y, spin, reference);
    }
  }
  Kokkos::finalize();
  return 0;
}
