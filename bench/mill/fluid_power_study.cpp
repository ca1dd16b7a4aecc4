// The fluid-only HIG5 (issue 6): water or the slurry in the chamber of the
// simplified mill (geometry/hig5_mill's dimensions), the agitator (shaft and
// discs) turning up a linear ramp to the final speed, the fluid's torque on
// it from the wall reaction (solver/pfem/wall_load) and the power the drive
// puts into the fluid, P = −T_fluid·ω. Every wall is a surface of
// revolution, so the nodes stay fixed (Eulerian, with the convective term)
// and the agitator's nodes are held at ω·ẑ × x (solver/pfem/revolved_chamber).
// Reduced by default: the bottom disc and one more, the chamber cut above
// them. The inlet patch in the floor delivers 0.24 m³/h (paper Sec. 3.4),
// the outlet patch in the lid holds p = 0 (positions and sizes as
// geometry/hig5_mill's).
//
//   fluid_power_study [--fluid water|slurry] [--discs N] [--spacing H]
//                     [--end T] [--ramp T] [--inflow Q] [--csv FILE] RPM...
//
// prints one line per speed: nodes, steps, wall time, the mean and
// standard deviation of the power over the last quarter of the run, and
// the mean outflow then against the inflow.

#include "geometry/hig5_mill.hpp"
#include "solver/pfem/revolved_chamber.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

using namespace millsim;

namespace {

[[noreturn]] void usage(const std::string& why)
{
  std::cerr << "fluid_power_study: " << why
            << "\nusage: fluid_power_study [--fluid water|slurry] [--discs N] [--spacing M] [--end S] [--ramp S] [--inflow "
               "M3_PER_S] [--csv FILE] "
               "RPM...\n";
  std::exit(2);
}

double positive(const std::string& option, const char* text)
{
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(value > 0)) usage(option + " expects a positive number, not '" + text + "'");
  return value;
}

}  // namespace

int main(int argc, char** argv)
{
  std::string fluid_name = "water", csv;
  int discs = 2;
  double spacing = 0.005, end = 1.0, ramp = 0.5;  // m, s, s (paper: the speed ramps over 0.5 s)
  double inflow = 0.24 / 3600;                    // m³/s (paper Sec. 3.4)
  std::vector<double> speeds;                     // rpm
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto value = [&]() -> const char* {
      if (a + 1 >= argc) usage(arg + " needs a value");
      return argv[++a];
    };
    if (arg == "--fluid") {
      fluid_name = value();
      if (fluid_name != "water" && fluid_name != "slurry") usage("--fluid expects water or slurry, not '" + fluid_name + "'");
    } else if (arg == "--discs") {
      discs = static_cast<int>(positive(arg, value()));
    } else if (arg == "--spacing") {
      spacing = positive(arg, value());
    } else if (arg == "--end") {
      end = positive(arg, value());
    } else if (arg == "--ramp") {
      ramp = positive(arg, value());
    } else if (arg == "--inflow") {
      inflow = positive(arg, value());
    } else if (arg == "--csv") {
      csv = value();
    } else {
      speeds.push_back(positive("a speed (rpm)", arg.c_str()));
    }
  }
  if (speeds.empty()) usage("no speed given");
  // PARAMETERS.md Table 1.
  const pfem::Fluid fluid =
      fluid_name == "water" ? pfem::Fluid::newtonian(1000.0, 1.0e-3) : pfem::Fluid::cross(1480.0, 1.498, 0.006, 0.579, 1.331);

  geometry::Hig5Dimensions d;
  if (discs > d.disc_count) usage("--discs: the HIG5 has " + std::to_string(d.disc_count));
  d.disc_count = discs;
  d.chamber_height = std::min(d.chamber_height, d.bottom_clearance + discs * d.disc_spacing);  // cut half a gap above the last disc
  const pfem::RevolvedChamber chamber = pfem::hig5_chamber(d);

  const Eigen::Vector3d gravity(0, 0, -9.81);
  std::ofstream series;
  if (!csv.empty()) {
    series.open(csv);
    if (!series) usage("cannot write " + csv);
    series << "rpm,time_s,omega_rad_s,torque_Nm,power_W,outflow_m3_s,dissipation_W\n";
  }
  for (double rpm : speeds) {
    const pfem::ChamberFluid nodes = pfem::chamber_fluid(chamber, spacing);
    const std::unique_ptr<pfem::FluidDomain> water = pfem::chamber_domain(chamber, nodes, fluid, inflow);
    double inlet_speed = 0;  // m/s, the plug's
    for (std::size_t a = 0; a < nodes.inlet.size(); ++a)
      if (nodes.inlet[a]) inlet_speed = std::max(inlet_speed, water->nodes().wall_velocity[a].z());
    const double omega_final = rpm * 2 * std::acos(-1.0) / 60;
    auto omega_at = [&](double t) { return omega_final * std::min(1.0, t / ramp); };
    const auto start = std::chrono::steady_clock::now();
    double t = 0, next_limit = 0, next_report = 0.05 * end;
    long long steps = 0;
    std::vector<double> window;  // powers over the last quarter
    double window_outflow = 0;   // their steps' outflows, summed
    double window_dissipation = 0;  // W, their steps' viscous dissipation, summed
    try {
      while (t < end - 1e-12) {
        const double limit = steps == 0 ? spacing / (omega_final * chamber.discs.front().radius) : next_limit;
        // Steps of at most min(1 ms, half the convective limit), the rest
        // to the end split evenly: a sliver of a last step would put a
        // splitting error of order ρ/Δt into the pressure and the torque.
        const double largest = std::min(1e-3, 0.5 * limit), remaining = end - t;
        const double dt = remaining / std::ceil(remaining / largest);
        t += dt;
        water->set_agitator_speed(omega_at(t));
        const pfem::FluidStepReport report = water->advance(dt, gravity).step;
        next_limit = report.stable_step();
        ++steps;
        const double torque = water->agitator_torque(gravity);
        const double power = -torque * omega_at(t);
        if (t >= next_report || t >= end - 1e-12) {  // progress on stderr: every 5% of the run
          const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          std::fprintf(stderr, "%g rpm: t = %.3f of %.3f s, %lld steps, %.0f s so far, ETA %.0f s; last pressure solve %.3g s\n",
                       rpm, t, end, steps, elapsed, elapsed * (end - t) / t, report.solve_s);
          next_report += 0.05 * end;
        }
        const double out = water->outflow_rate();
        const double dissipation = pfem::viscous_dissipation(water->nodes(), water->mesh(), fluid);  // W
        if (t >= 0.75 * end) window_dissipation += dissipation;
        if (t >= 0.75 * end) {
          window.push_back(power);
          window_outflow += out;
        }
        if (series) series << rpm << ',' << t << ',' << omega_at(t) << ',' << torque << ',' << power << ',' << out << ',' << dissipation << '\n';
      }
    } catch (const pfem::FluidDivergence& e) {
      std::printf("%g rpm: diverged at t = %.4g s (step %lld): %s\n", rpm, t, steps, e.what());
      continue;
    }
    double mean = 0, square = 0;
    for (double p : window) mean += p / static_cast<double>(window.size());
    for (double p : window) square += (p - mean) * (p - mean) / static_cast<double>(window.size());
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf(
        "%s, %d discs, spacing %.4g m: %g rpm: %zu nodes, %zu tetrahedra, %lld steps, %.1f s wall (%.1f s per simulated second); "
        "fluid power over t >= %.3g s: %.4g W (std %.3g W); inflow %.4g m3/s (inlet speed %.3g m/s), mean outflow then %.4g "
        "m3/s; viscous dissipation then %.4g W\n",
        fluid_name.c_str(), discs, spacing, rpm, water->nodes().size(), water->mesh().tetrahedra.size(), steps, wall, wall / end, 0.75 * end, mean,
        std::sqrt(square), inflow, inlet_speed, window_outflow / static_cast<double>(window.size()),
        window_dissipation / static_cast<double>(window.size()));
    std::fflush(stdout);
  }
  return 0;
}
