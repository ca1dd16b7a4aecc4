// A small stirred mill end to end (tests/scenes/small_mill.toml): the energy
// balance of the window (drive work = work absorbed by the contacts + change
// of the media's kinetic and potential energy), power = torque × ω at
// constant speed, wear on the parts the beads rub, the parts in the frames;
// and bad mill input refused with exit 2 before any work.

#include "process.hpp"
#include "solver/io/hdf5_file.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

namespace millsim::testing {
namespace {

namespace fs = std::filesystem;

fs::path small_mill() { return fs::path(MILLSIM_SOURCE_DIR) / "tests" / "scenes" / "small_mill.toml"; }

TEST(MillRun, EnergyBalanceTorquePowerAndWear)
{
  const auto dir = scratch_directory("mill") / "run";
  ASSERT_EQ(run_millsim({"run", small_mill().string(), "--out", dir.string(), "--quiet"}).exit_code, 0);
  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  const auto& balance = summary.at("energy_balance");
  // The 2%. Velocity Verlet's work–energy error is second order in
  // the step: measured −0.03% here at c_t = 0.2 and −0.005% at c_t = 0.1.
  EXPECT_NEAR(balance.at("relative_error").get<double>(), 0.0, 0.02);
  EXPECT_GT(balance.at("drive_work_J").get<double>(), 0.0);
  EXPECT_GT(balance.at("contact_work_J").get<double>(), 0.0);  // contacts dissipate
  // The window lies after the ramp: ω = 600 rpm every step, so the mean power
  // is the mean torque times ω up to round-off.
  const double omega = 600 * 2 * M_PI / 60;
  EXPECT_NEAR(summary.at("power_W_mean").get<double>(), omega * summary.at("torque_Nm_mean").get<double>(),
              1e-9 * summary.at("power_W_mean").get<double>());
  EXPECT_GT(summary.at("power_W_mean").get<double>(), 0.0);
  for (const char* part : {"casing", "disc_1"})
    EXPECT_GT(summary.at("wear").at(part).at("wear_volume_m3").get<double>(), 0.0) << part;

  // No bead was inserted inside the disc (a closed solid): every centre in
  // the disc's slab lies beyond its rim.
  {
    io::Hdf5Handle first = io::open_hdf5_file((dir / "frames" / "frame_000000.h5").string());
    const auto x = io::read_real_dataset(first.id(), "particles/position");
    for (std::size_t i = 0; i < x.size() / 3; ++i)
      if (x[3 * i + 2] > 0.008 && x[3 * i + 2] < 0.013) {
        EXPECT_GT(std::hypot(x[3 * i], x[3 * i + 1]), 0.018) << "bead " << i;
      }
  }
  io::Hdf5Handle frame = io::open_hdf5_file((dir / "frames" / "frame_000010.h5").string());
  for (const char* part : {"casing", "shaft", "disc_1"})
    EXPECT_EQ(io::read_real_dataset(frame.id(), std::string("meshes/") + part + "/wear_depth").size(),
              io::dataset_shape(frame.id(), std::string("meshes/") + part + "/triangles")[0])
        << part;
}

TEST(MillRun, WindowWhileTheBedStillFallsIsReportedUnsteady)
{
  // small_mill inserts its beads over the whole chamber height: in
  // [0, 0.04] s they are still falling, and the potential energy they give up
  // dwarfs the drive's work during the ramp (which only starts at 0.02 s).
  const auto dir = scratch_directory("mill_unsteady") / "run";
  const ProcessResult r = run_millsim({"run", small_mill().string(), "--out", dir.string(), "--quiet", "--set", "simulation.end_time=0.04",
                                       "--set", "power.window_start=0"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto balance = nlohmann::json::parse(slurp(dir / "summary.json")).at("energy_balance");
  EXPECT_FALSE(balance.at("window_steady").get<bool>());
  EXPECT_LT(balance.at("media_energy_change_ratio").get<double>(), -0.05);
  EXPECT_NE(r.err.find("is not steady"), std::string::npos) << r.err;
  // ... and names the keys that move the window.
  EXPECT_NE(r.err.find("settle longer (mill.start_time) or start the window later (power.window_start)"), std::string::npos) << r.err;
  // The balance still closes (the 2%): a window open from t = 0 counts
  // from the energy at t = 0.
  EXPECT_NEAR(balance.at("relative_error").get<double>(), 0.0, 0.02);
}

TEST(MillRun, BadMillInputIsRefusedWithTheKeyNamed)
{
  const ProcessResult wide = run_millsim({"check", small_mill().string(), "--set", "mill.disc_diameter=0.06"});
  EXPECT_EQ(wide.exit_code, 2);
  EXPECT_NE(wide.err.find("mill.disc_diameter"), std::string::npos) << wide.err;
  const auto dir = scratch_directory("mill_stl");
  const ProcessResult wide_run =
      run_millsim({"run", small_mill().string(), "--out", (dir / "wide").string(), "--quiet", "--set", "mill.disc_diameter=0.06"});
  EXPECT_EQ(wide_run.exit_code, 2);
  EXPECT_NE(wide_run.err.find("mill.disc_diameter"), std::string::npos) << wide_run.err;
  EXPECT_FALSE(fs::exists(dir / "wide" / "summary.json"));  // before any work

  const fs::path stl = write_text(dir / "broken.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\n");
  const fs::path scene = write_text(dir / "scene.toml", slurp(small_mill()) + "\n[mesh_walls.lid]\nfile = \"broken.stl\"\nmaterial = \"steel\"\n");
  const ProcessResult broken = run_millsim({"run", scene.string(), "--out", (dir / "run").string(), "--quiet"});
  EXPECT_EQ(broken.exit_code, 2);
  EXPECT_NE(broken.err.find("mesh_walls.lid.file"), std::string::npos) << broken.err;
  EXPECT_NE(broken.err.find("line 5"), std::string::npos) << broken.err;
  EXPECT_FALSE(fs::exists(dir / "run" / "summary.json"));  // before any work
}

TEST(MillRun, StlPartHoldsTheBedAndTheRunDirectoryReadsBack)
{
  // A floor plate from an ASCII STL file in millimetres (scale 0.001), 1 mm
  // above the floor of tests/scenes/small_bed.toml's box, under its beads.
  const auto dir = scratch_directory("stl_run");
  fs::create_directories(dir / "parts");
  write_text(dir / "parts" / "plate.stl", "solid plate\n"
                                          "facet normal 0 0 1\nouter loop\nvertex -5 -5 1\nvertex 25 -5 1\nvertex 25 25 1\nendloop\nendfacet\n"
                                          "facet normal 0 0 1\nouter loop\nvertex -5 -5 1\nvertex 25 25 1\nvertex -5 25 1\nendloop\nendfacet\n"
                                          "endsolid plate\n");
  std::string bed = slurp(fs::path(MILLSIM_SOURCE_DIR) / "tests" / "scenes" / "small_bed.toml");
  const auto replace = [&bed](const std::string& from, const std::string& to) {
    ASSERT_NE(bed.find(from), std::string::npos) << from;
    bed.replace(bed.find(from), from.size(), to);
  };
  replace("lower = [0.0, 0.0, 0.0]\nupper = [0.02, 0.02, 0.02]", "lower = [0.0, 0.0, 0.002]\nupper = [0.02, 0.02, 0.02]");
  const fs::path scene = write_text(dir / "scene.toml", bed + "\n[mesh_walls.plate]\nfile = \"parts/plate.stl\"\nscale = 0.001\nmaterial = \"steel\"\n");
  const fs::path run = dir / "run";
  ASSERT_EQ(run_millsim({"run", scene.string(), "--out", run.string(), "--quiet", "--set", "simulation.end_time=0.05",
                         "--set", "power.window_start=0"}).exit_code, 0);
  io::Hdf5Handle frame = io::open_hdf5_file((run / "frames" / "frame_000005.h5").string());
  const auto x = io::read_real_dataset(frame.id(), "particles/position");
  const auto r = io::read_real_dataset(frame.id(), "particles/radius");
  double lowest = 1;
  for (std::size_t i = 0; i < r.size(); ++i) lowest = std::min(lowest, x[3 * i + 2] - r[i]);
  // Resting on the plate at z = 1 mm: overlaps of at most 1% of a radius
  // (contact.max_overlap_ratio would have stopped the run otherwise).
  EXPECT_GT(lowest, 0.001 - 0.01 * 1.5e-3);
  EXPECT_LT(lowest, 0.0011);  // and the bed does rest on it
  // The run's scene.toml names the STL file absolutely: it checks from anywhere.
  EXPECT_EQ(run_millsim({"check", (run / "scene.toml").string()}).exit_code, 0);
}

}  // namespace
}  // namespace millsim::testing
