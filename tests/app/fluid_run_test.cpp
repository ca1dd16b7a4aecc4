// The fluid through the whole path (scene, run, outputs): a water column at
// rest against the hydrostatic closed form, the outputs ParaView and h5py
// read, a forced too-large time step stopped with exit 3, and the fluid in
// the mill: the drive's power against the viscous dissipation it becomes.

#include "process.hpp"
#include "solver/io/hdf5_file.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace millsim::testing {
namespace {

std::filesystem::path fluid_column_scene()
{
  return std::filesystem::path(MILLSIM_SOURCE_DIR) / "tests" / "scenes" / "fluid_column.toml";
}

// The last row of a run's timeseries.csv, by column name (without the unit).
double last_value(const std::filesystem::path& dir, const std::string& name)
{
  const std::vector<double> column = timeseries_column(dir, name);
  if (column.empty()) throw std::runtime_error("timeseries.csv has no rows");
  return column.back();
}

TEST(FluidRun, ColumnAtRestIsHydrostaticInTheOutputs)
{
  const auto dir = scratch_directory("fluid_column") / "run";
  const ProcessResult r = run_millsim({"run", fluid_column_scene().string(), "--out", dir.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;

  io::Hdf5Handle results = io::open_hdf5_file((dir / "results.h5").string());
  const auto times = io::read_real_dataset(results.id(), "time");
  // t = 0, every 11 steps of 0.903 ms (0.01 s rounded to whole steps), and the end.
  ASSERT_EQ(times.size(), 5u);
  EXPECT_NEAR(times.back(), 0.03, 1e-3);  // the end: within a step (0.903 ms) of end_time
  const std::string last = "frames/000004/fluid/";
  const auto x = io::read_real_dataset(results.id(), last + "position");
  const auto u = io::read_real_dataset(results.id(), last + "velocity");
  const auto p = io::read_real_dataset(results.id(), last + "pressure");
  const auto shear = io::read_real_dataset(results.id(), last + "shear_rate");
  const auto mu = io::read_real_dataset(results.id(), last + "viscosity");
  ASSERT_EQ(x.size(), 3 * 6 * 6 * 11u) << "the box's 6 × 6 × 11 lattice nodes, none merged or added";
  ASSERT_EQ(p.size(), x.size() / 3);
  ASSERT_EQ(shear.size(), mu.size());
  const double rho = 1000, g = 9.81, H = 0.04;  // fluid_column.toml: water, free surface at z = H
  for (std::size_t a = 0; a < p.size(); ++a) {
    // 1% of ρ·g·H (the bound); the discrete solution of a linear
    // field is exact to round-off, so this has a wide margin.
    EXPECT_NEAR(p[a], rho * g * (H - x[3 * a + 2]), 0.01 * rho * g * H) << "node " << a;
    // Spurious currents: the stand-alone hydrostatic test stays below 1e-12 m/s;
    // 1e-9 m/s is a millionth of the free-fall speed over one spacing.
    for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(u[3 * a + k]), 1e-9) << "node " << a;
  }
  for (double m : mu) EXPECT_DOUBLE_EQ(m, 1.052e-3);  // water is Newtonian

  const std::string xdmf = slurp(dir / "results.xdmf");
  EXPECT_NE(xdmf.find("TopologyType=\"Tetrahedron\""), std::string::npos);
  for (const char* field : {"\"velocity\"", "\"pressure\"", "\"shear_rate\"", "\"viscosity\""})
    EXPECT_NE(xdmf.find(std::string("Attribute Name=") + field), std::string::npos) << field;

  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(summary["status"], "completed");
  const auto& fluid = summary["fluid"];
  // The box's volume, 0.02 × 0.02 × 0.04 m³, meshed exactly (round-off).
  EXPECT_NEAR(fluid["volume_initial_m3"].get<double>(), 0.02 * 0.02 * 0.04, 1e-15);
  // At rest the nodes do not move: the volume changes by the round-off of
  // re-summing the same tetrahedra (about 1e-16), 1e-12 a wide margin.
  EXPECT_LT(fluid["largest_volume_change"].get<double>(), 1e-12) << "at rest: no drift";
  EXPECT_EQ(fluid["remeshes"], 1) << "at rest: meshed once";
  for (const char* key : {"remesh", "assemble", "factorise", "solve"}) EXPECT_TRUE(fluid["times_s"].contains(key)) << key;

  const std::string timeseries = slurp(dir / "timeseries.csv");
  for (const char* column : {"fluid_volume [m³]", "fluid_kinetic_energy [J]", "fluid_x_max [m]", "fluid_solve_time [s]"})
    EXPECT_NE(timeseries.find(column), std::string::npos) << column;
  EXPECT_EQ(timeseries.find("contacts"), std::string::npos) << "no particle columns in a fluid-only run";
}

TEST(FluidRun, SlurryColumnAtRestIsHydrostaticWithTheZeroShearViscosity)
{
  // The same column as the Cross slurry of paper Table 1: at rest the shear
  // rate is zero, so every tetrahedron has μ(0) = μ0 (Eq. 13), and the
  // pressure is ρg(H − z) with the slurry's density.
  const auto dir = scratch_directory("slurry_column") / "run";
  const ProcessResult r =
      run_millsim({"run", fluid_column_scene().string(), "--out", dir.string(), "--quiet", "--set", "fluid.model=cross", "--set",
                   "fluid.density=1480.0", "--set", "fluid.viscosity=1.498", "--set", "fluid.viscosity_infinity=0.006", "--set",
                   "fluid.time_constant=0.579", "--set", "fluid.rate_index=1.331"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  io::Hdf5Handle results = io::open_hdf5_file((dir / "results.h5").string());
  const std::string last = "frames/000004/fluid/";
  const auto x = io::read_real_dataset(results.id(), last + "position");
  const auto p = io::read_real_dataset(results.id(), last + "pressure");
  const auto mu = io::read_real_dataset(results.id(), last + "viscosity");
  const double rho = 1480, g = 9.81, H = 0.04;
  for (std::size_t a = 0; a < p.size(); ++a)
    EXPECT_NEAR(p[a], rho * g * (H - x[3 * a + 2]), 0.01 * rho * g * H) << "node " << a;  // 1%, as above
  // Round-off shear rates (velocities of 1e-12 m/s over mm) leave μ at μ0
  // to far better than 1e-9 Pa·s.
  for (double m : mu) EXPECT_NEAR(m, 1.498, 1e-9);
  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(summary["fluid"]["model"], "cross");
}

TEST(FluidRun, DuctDeliversItsInflowAtTheOutlet)
{
  // tests/scenes/duct_flow.toml: 1.6e-8 m³/s into a 4 × 4 mm duct on a fixed
  // lattice, open at the far end, run to twice the viscous time.
  const auto dir = scratch_directory("duct") / "run";
  const auto scene = std::filesystem::path(MILLSIM_SOURCE_DIR) / "tests" / "scenes" / "duct_flow.toml";
  const ProcessResult r = run_millsim({"run", scene.string(), "--out", dir.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double rate = 1.6e-8;
  EXPECT_NEAR(last_value(dir, "fluid_inflow_rate"), rate, 1e-9 * rate);   // the plug is scaled to its P1 flux: round-off
  EXPECT_NEAR(last_value(dir, "fluid_outflow_rate"), rate, 0.01 * rate);  // the 1% at steady state
  EXPECT_EQ(last_value(dir, "fluid_volume_change"), 0.0) << "fixed nodes: the mesh and its volume do not change";
}

TEST(FluidRun, AForcedTooLargeTimeStepIsStoppedWithTheCause)
{
  const auto dir = scratch_directory("fluid_too_fast") / "run";
  // 2 m/s across a 4 mm spacing: h/U = 2 ms, so 10 ms is refused ...
  const std::vector<std::string> fast = {"--set", "fluid.initial_velocity=[2.0, 0.0, 0.0]", "--set", "simulation.time_step=0.01"};
  std::vector<std::string> check = {"check", fluid_column_scene().string()};
  check.insert(check.end(), fast.begin(), fast.end());
  const ProcessResult refused = run_millsim(check);
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("simulation.force_time_step = true"), std::string::npos) << refused.err;
  // ... and when forced, the first step is stopped (exit 3) naming the fluid.
  std::vector<std::string> run = {"run",   fluid_column_scene().string(),    "--out", dir.string(), "--quiet",
                                  "--set", "simulation.force_time_step=true"};
  run.insert(run.end(), fast.begin(), fast.end());
  const ProcessResult r = run_millsim(run);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("numerical failure at step 1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("convective limit"), std::string::npos) << "the cause, not a runaway speed: " << r.err;
  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_EQ(summary["error"]["entity"].get<std::string>().rfind("fluid", 0), 0u) << summary["error"];
  EXPECT_EQ(summary["error"]["last_complete_output_step"], 0);
  // The output at t = 0 stays complete and readable.
  io::Hdf5Handle results = io::open_hdf5_file((dir / "results.h5").string());
  EXPECT_EQ(io::read_real_dataset(results.id(), "frames/000000/fluid/position").size(), 3 * 6 * 6 * 11u);
}


std::filesystem::path small_mill_fluid() { return std::filesystem::path(MILLSIM_SOURCE_DIR) / "tests" / "scenes" / "small_mill_fluid.toml"; }

TEST(MillFluidRun, DrivePowerBecomesTheViscousDissipation)
{
  // tests/scenes/small_mill_fluid.toml: a viscous fluid stirred by one disc
  // at 60 rpm, laminar, run to steady state. The first law: the drive's
  // power (the fluid's torque on the agitator, from the wall reaction,
  // times ω) equals the viscous dissipation ∫2μD:D dV, within 2%: the
  // stabilisation's own dissipation at cell Péclet numbers near 1, and the
  // last of the spin-up (measured: +0.30%).
  const auto dir = scratch_directory("mill_fluid") / "run";
  const ProcessResult r = run_millsim({"run", small_mill_fluid().string(), "--out", dir.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  const double power = summary.at("power_W_mean").get<double>();
  const double dissipation = last_value(dir, "fluid_dissipation");
  EXPECT_GT(power, 0.0);
  EXPECT_NEAR(power, dissipation, 0.02 * dissipation);
  EXPECT_TRUE(summary.at("fluid_spin_up").at("window_steady").get<bool>());
  // The window's own balance, summed every step, agrees: what neither the
  // viscous dissipation nor the kinetic energy took is within the same 2%,
  // and the run does not call the mesh too coarse.
  EXPECT_LT(std::abs(summary.at("fluid_spin_up").at("unresolved_ratio").get<double>()), 0.02);
  EXPECT_EQ(r.err.find("dissipated by the convection's stabilisation"), std::string::npos) << r.err;
  // All of it is the fluid's: no media.
  EXPECT_EQ(summary.at("power_fluid_W_mean").get<double>(), power);
  EXPECT_EQ(summary.at("power_contact_W_mean").get<double>(), 0.0);
  // The same per-step values summed twice (round-off of the interval's mean).
  EXPECT_NEAR(last_value(dir, "fluid_power"), last_value(dir, "power"), 1e-12 * power);
  // ω = 60 rpm through the whole window (after the ramp): P = T·ω, the two
  // means over the window's steps differing by their round-off only.
  EXPECT_NEAR(power, summary.at("torque_Nm_mean").get<double>() * 2 * M_PI, 1e-9 * power);
  // A resolved flow driven by its walls is nowhere faster than they are
  // (the overshoot warning's premise); the wall nodes themselves make it 1
  // (1e-12: the ratio's round-off).
  EXPECT_LE(summary.at("fluid").at("largest_speed_over_wall_speed").get<double>(), 1.0 + 1e-12);
  EXPECT_EQ(r.err.find("times as fast as its fastest wall"), std::string::npos) << r.err;
  // The fixed nodes' chamber does not change its volume.
  EXPECT_EQ(summary.at("fluid").at("largest_volume_change").get<double>(), 0.0);
  // The frames hold the fluid and the mill's parts (turned).
  io::Hdf5Handle results = io::open_hdf5_file((dir / "results.h5").string());
  EXPECT_GT(io::read_real_dataset(results.id(), "frames/000000/fluid/position").size(), 0u);
  for (const char* part : {"casing", "shaft", "disc_1"})
    EXPECT_GT(io::read_real_dataset(results.id(), std::string("frames/000000/meshes/") + part + "/vertices").size(), 0u) << part;
}

TEST(MillFluidRun, AMeshTooCoarseForTheFlowIsReported)
{
  // The same chamber at 10 000 rpm (a rim speed of 63 m/s) on nodes 1 cm
  // apart: the scene's cell Péclet number of 1.4 at 60 rpm and 7.5 mm grows
  // 167 × 1.33 times, to about 310, far beyond what the mesh resolves, so
  // the stabilisation takes a large share of the drive's work. The run
  // must say so (beyond a tenth) and report the share.
  const auto dir = scratch_directory("mill_fluid_coarse") / "run";
  const ProcessResult r = run_millsim({"run", small_mill_fluid().string(), "--out", dir.string(), "--quiet", "--set", "mill.speed_rpm=1e4",
                                       "--set", "mill.ramp_time=0.001", "--set", "simulation.end_time=0.002", "--set", "output.interval=0.0005",
                                       "--set", "power.window_start=0.0015", "--set", "fluid.node_spacing=0.01"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto balance = nlohmann::json::parse(slurp(dir / "summary.json")).at("fluid_spin_up");
  EXPECT_GT(balance.at("unresolved_ratio").get<double>(), 0.1) << balance;
  EXPECT_NE(r.err.find("dissipated by the convection's stabilisation on a mesh too coarse for the flow"), std::string::npos) << r.err;
}

// The flux ∫u_z dA of the P1 velocity through the plane z = z0 (m³/s),
// summed over the tetrahedra it cuts: each cut is a triangle or a
// quadrilateral, fanned into triangles over which the linear u_z integrates
// to the area times the mean of the corners' values.
double flux_through_plane(const std::vector<double>& x, const std::vector<double>& u, const std::vector<double>& tetrahedra, double z0)
{
  double flux = 0;
  for (std::size_t e = 0; e + 4 <= tetrahedra.size(); e += 4) {
    std::array<double, 4> side;
    std::array<std::size_t, 4> node;
    for (int a = 0; a < 4; ++a) {
      node[a] = static_cast<std::size_t>(tetrahedra[e + a]);
      side[a] = x[3 * node[a] + 2] - z0;
    }
    std::vector<std::array<double, 3>> cut;  // x, y and u_z where an edge crosses the plane
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        if ((side[a] < 0) != (side[b] < 0)) {
          const double w = side[a] / (side[a] - side[b]);
          const auto along = [&](const std::vector<double>& f, int k) { return f[3 * node[a] + k] + w * (f[3 * node[b] + k] - f[3 * node[a] + k]); };
          cut.push_back({along(x, 0), along(x, 1), along(u, 2)});
        }
    if (cut.size() < 3) continue;
    double cx = 0, cy = 0;
    for (const auto& c : cut) cx += c[0] / cut.size(), cy += c[1] / cut.size();
    std::sort(cut.begin(), cut.end(), [&](const auto& p, const auto& q) { return std::atan2(p[1] - cy, p[0] - cx) < std::atan2(q[1] - cy, q[0] - cx); });
    for (std::size_t k = 1; k + 1 < cut.size(); ++k) {
      const double area = 0.5 * std::abs((cut[k][0] - cut[0][0]) * (cut[k + 1][1] - cut[0][1]) - (cut[k][1] - cut[0][1]) * (cut[k + 1][0] - cut[0][0]));
      flux += area * (cut[0][2] + cut[k][2] + cut[k + 1][2]) / 3;
    }
  }
  return flux;
}

TEST(MillFluidRun, TheOutletPassesTheInflow)
{
  // The same chamber with the paper's 0.24 m³/h through the inlet: the
  // chamber runs full on fixed nodes, so what comes in must go out; the
  // outlet's plug (FluidDomainSettings::plug_outflow) carries it out to
  // round-off every step, and the volume does not change (both plugs are
  // set to a P1 flux: bookkeeping), and the flow carries the rate through
  // the chamber between them (continuity, below).
  const auto dir = scratch_directory("mill_fluid_inflow") / "run";
  const ProcessResult r = run_millsim({"run", small_mill_fluid().string(), "--out", dir.string(), "--quiet", "--set",
                                       "fluid.inflow.rate=6.667e-5", "--set", "simulation.end_time=0.2", "--set",
                                       "power.window_start=0.1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double rate = 6.667e-5;
  EXPECT_NEAR(last_value(dir, "fluid_inflow_rate"), rate, 1e-9 * rate);  // the plug is scaled to its P1 flux
  EXPECT_NEAR(last_value(dir, "fluid_outflow_rate"), rate, 1e-9 * rate);  // a plug of the same P1 flux: round-off
  EXPECT_EQ(last_value(dir, "fluid_volume_change"), 0.0);
  // Continuity between the two: the volume under any horizontal plane is
  // fixed, so the flow through the plane is the inflow at every instant
  // (below the disc, between disc and lid, near the lid; the last frame).
  // The stabilised scheme holds continuity weakly (∫N_a∇·u plus its
  // pressure term τ∇p), not as the P1 flux through a plane: on nodes
  // 7.5 mm apart that defect is a few percent (measured +2.0%, +3.9% and
  // −2.0%); 5% bounds it, and a plug or a continuity that is off by the
  // rate itself fails.
  io::Hdf5Handle results = io::open_hdf5_file((dir / "results.h5").string());
  const std::size_t last = io::read_real_dataset(results.id(), "time").size() - 1;
  const auto x = io::read_real_dataset(results.id(), frame_dataset(last, "fluid/position"));
  const auto u = io::read_real_dataset(results.id(), frame_dataset(last, "fluid/velocity"));
  const auto tetrahedra = io::read_real_dataset(results.id(), frame_dataset(last, "fluid/tetrahedra"));
  for (const double z : {0.015, 0.035, 0.045}) EXPECT_NEAR(flux_through_plane(x, u, tetrahedra, z), rate, 0.05 * rate) << "z = " << z;
}

TEST(MillFluidRun, ATimeStepBeyondTheConvectiveLimitIsStopped)
{
  // 600 rpm with the step derived for 60 rpm's rim speed (forced): the
  // fluid moves across its shortest edges in a step; exit 3 with the cause.
  const auto dir = scratch_directory("mill_fluid_fast") / "run";
  const ProcessResult r = run_millsim({"run", small_mill_fluid().string(), "--out", dir.string(), "--quiet", "--set",
                                       "mill.speed_rpm=600", "--set", "simulation.time_step=0.004", "--set",
                                       "simulation.force_time_step=true"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("convective limit"), std::string::npos) << r.err;
  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(summary["status"], "failed");
}

}  // namespace
}  // namespace millsim::testing
