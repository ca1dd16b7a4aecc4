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
    const double mu = 0.092, e = 0.98, R = 2.5e-3, m = sphere_mass(R, 4000);
    const double e_star = 1 / ((1 - 0.23 * 0.23) / 380e9 + (1 - 0.33 * 0.33) / 70e9);
    const double overlap = std::pow(15 * m * 3.9 * 3.9 / (16 * e_star * std::sqrt(R)), 0.4);
    std::printf("| θ (°) | e_t | rigid-body e_t | ω' (rad/s) | rigid-body ω' | Chung & Ooi measured e_t |\n|---|---|---|---|---|---|\n");
    const double measured[] = {0.95, 0.69, 0.62, 0.62, 0.63};
    for (int degrees = 5; degrees <= 85; degrees += 5) {
      const double theta = degrees * M_PI / 180;
      ImpactSetup s;
      s.radius = R;
      s.density = 4000;
      s.speed = 3.9;
      s.angle = theta;
      s.against_wall = true;
      s.stiffness = m * 3.9 * 3.9 / (overlap * overlap);
      s.pair = {damping_ratio_for(e), 2.0 / 7.0, 0.0, mu, 0.0};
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
