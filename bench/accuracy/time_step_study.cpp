// Accuracy against cost of the DEM time step: for time_step_factor c_t
// (Δt = c_t·√(m/k), paper Sec. 3.1) the error of a binary impact's
// restitution and contact time against the closed forms (VALIDATION.md §1),
// and the wall time of one contact. Prints CSV on stdout; bench/accuracy/run
// adds the dense-bed runs and draws the chart.

#include "tests/verification/impact.hpp"

#include <chrono>
#include <cstdio>

int main()
{
  millsim::initialize_kokkos(1);
  {
    using namespace millsim::testing;
    std::printf("time_step_factor,steps_per_contact,restitution_error_particle,restitution_error_wall,contact_time_error_particle,wall_seconds_per_contact\n");
    const double e = 0.5;  // a typical bead restitution for ζ = 0.2155
    for (double c_t : {0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.8, 0.85}) {
      ImpactSetup s;
      s.pair = frictionless(damping_ratio_for(e));
      // Particle–particle: k = s/2 per particle and m* = m/2, so t_c/Δt = π/(c_t·√(1−ζ²)).
      const double zeta = damping_ratio_for(e);
      s.steps_per_contact = M_PI / (c_t * std::sqrt(1 - zeta * zeta));
      const auto start = std::chrono::steady_clock::now();
      const ImpactMeasurement pp = measure_impact(s);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      ImpactSetup w = s;
      w.against_wall = true;  // m* = m: √2 more steps per contact at the same Δt
      w.steps_per_contact = s.steps_per_contact * std::sqrt(2.0);
      const ImpactMeasurement pw = measure_impact(w);
      const double m_eff = 0.5 * sphere_mass(s.radius, s.density);
      const double t_c = M_PI / (std::sqrt(s.stiffness / m_eff) * std::sqrt(1 - zeta * zeta));
      std::printf("%g,%.4g,%.6e,%.6e,%.6e,%.6e\n", c_t, s.steps_per_contact, (pp.restitution - e) / e, (pw.restitution - e) / e,
                  (pp.contact_time - t_c) / t_c, seconds);
    }
  }
  Kokkos::finalize();
  return 0;
}
