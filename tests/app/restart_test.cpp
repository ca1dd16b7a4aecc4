// Starting from the saved state of an earlier run (particles.restart_from):
// the saved particles come back exactly, with their materials matched by
// name; a restarted ballistic flight continues on the closed-form parabola;
// and a restart that cannot work is refused before any step (exit 2).

#include "process.hpp"
#include "solver/io/hdf5_file.hpp"
#include "solver/scene/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace millsim::testing {
namespace {

namespace fs = std::filesystem;

std::vector<double> frame_field(const fs::path& run, std::size_t frame, const std::string& field)
{
  io::Hdf5Handle results = io::open_hdf5_file((run / "results.h5").string());
  return io::read_real_dataset(results.id(), frame_dataset(frame, "particles/" + field));
}

std::size_t frame_count(const fs::path& run)
{
  io::Hdf5Handle results = io::open_hdf5_file((run / "results.h5").string());
  return io::read_real_dataset(results.id(), "time").size();
}

fs::path small_bed() { return fs::path(MILLSIM_SOURCE_DIR) / "tests" / "scenes" / "small_bed.toml"; }

TEST(Restart, SavedBedComesBackExactlyWithMaterialsByName)
{
  const auto dir = scratch_directory("restart_bed");
  ASSERT_EQ(run_millsim({"run", small_bed().string(), "--out", (dir / "settle").string(), "--quiet"}).exit_code, 0);
  // The same bed in a scene with one more material, named so that it sorts
  // first: "bead" gets another index there.
  const fs::path scene = write_text(dir / "stir.toml", slurp(small_bed()) + "\n[materials.alumina]\ndensity = 3950.0\n");
  const ProcessResult r = run_millsim({"run", scene.string(), "--out", (dir / "stir").string(), "--quiet", "--set",
                                       "particles.restart_from=" + (dir / "settle").string(), "--set", "simulation.end_time=0.01"});
  ASSERT_EQ(r.exit_code, 0) << r.err;

  const std::size_t last = frame_count(dir / "settle") - 1;
  for (const char* field : {"position", "velocity", "angular_velocity", "radius", "mass", "id"}) {
    const auto saved = frame_field(dir / "settle", last, field);
    const auto restarted = frame_field(dir / "stir", 0, field);
    ASSERT_EQ(restarted.size(), saved.size()) << field;
    // Bitwise: doubles written and read back; the mass is recomputed from the
    // same density and radius by the same formula.
    for (std::size_t k = 0; k < saved.size(); ++k) ASSERT_EQ(restarted[k], saved[k]) << field << " " << k;
  }
  int bead = -1;
  const auto materials = scene::load_scene(scene.string()).materials;
  for (std::size_t m = 0; m < materials.size(); ++m)
    if (materials[m].name == "bead") bead = static_cast<int>(m);
  ASSERT_EQ(bead, 1);  // alumina, bead, steel
  for (double m : frame_field(dir / "stir", 0, "material")) ASSERT_EQ(m, bead);
  for (double m : frame_field(dir / "settle", last, "material")) ASSERT_EQ(m, 0);
}

TEST(Restart, BallisticFlightContinuesOnTheParabola)
{
  const auto dir = scratch_directory("restart_ballistic");
  ASSERT_EQ(run_millsim({"run", ballistic_scene().string(), "--out", (dir / "first").string(), "--quiet", "--set",
                         "simulation.end_time=0.1"})
                .exit_code,
            0);
  const ProcessResult r = run_millsim({"run", ballistic_scene().string(), "--out", (dir / "second").string(), "--quiet", "--set",
                                       "simulation.end_time=0.1", "--set", "particles.restart_from=" + (dir / "first").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto x0 = frame_field(dir / "first", 0, "position");
  io::Hdf5Handle results = io::open_hdf5_file((dir / "second" / "results.h5").string());
  const auto times = io::read_real_dataset(results.id(), "time");
  ASSERT_EQ(times.size(), 11u);  // t = 0 to 0.1 s every 0.01 s
  // ballistic.toml: v0 = (0.05, 0, 1) m/s, g = (0, 0, -9.81) m/s²; the second
  // run's time t is 0.1 s + t of the flight.
  const double v0[3] = {0.05, 0.0, 1.0}, g[3] = {0.0, 0.0, -9.81};
  for (std::size_t f = 0; f < times.size(); ++f) {
    const auto x = frame_field(dir / "second", f, "position");
    ASSERT_EQ(x.size(), x0.size());
    const double t = 0.1 + times[f];
    for (std::size_t i = 0; i < x.size(); ++i) {
      const int d = static_cast<int>(i % 3);
      // Round-off only, as in ballistic_run_test: 2000 steps × a few ulps of 0.1 m.
      EXPECT_NEAR(x[i], x0[i] + v0[d] * t + 0.5 * g[d] * t * t, 1e-12) << "frame " << f << " value " << i;
    }
  }
}

TEST(Restart, UnusableRestartsAreRefusedBeforeAnyStep)
{
  const auto dir = scratch_directory("restart_refused");
  ASSERT_EQ(run_millsim({"run", small_bed().string(), "--out", (dir / "settle").string(), "--quiet", "--set", "simulation.end_time=0.01"})
                .exit_code,
            0);
  const std::string from = "particles.restart_from=" + (dir / "settle").string();
  struct Case {
    std::vector<std::string> sets;
    std::string key, problem;
  };
  const std::vector<Case> cases = {
      {{"particles.restart_from=" + (dir / "nowhere").string()}, "particles.restart_from", "expected a run directory"},
      {{from, "particles.initial_size_ratio=0.9", "particles.growth_time=0.01"}, "particles.initial_size_ratio", "expected 1"},
      // small_bed draws 2–3 mm: a distribution of 2.6–3 mm leaves some out.
      {{from, "particles.sizes.media.diameter_min=2.6e-3", "particles.sizes.media.mean_diameter=2.8e-3"},
       "particles.sizes = diameters 0.0026 to 0.003 m",
       "cover the saved diameters"},
      {{from, "domain.upper=[0.02, 0.02, 0.002]"}, "particles.restart_from", "inside the domain"},
      {{}, "particles.region", "expected a table [particles.region]"},
  };
  // Without [particles.region], which a restart does not need.
  std::string text = slurp(small_bed());
  const std::size_t region = text.find("[particles.region]");
  ASSERT_NE(region, std::string::npos);
  text.erase(region, text.find("[particles.sizes") - region);
  const fs::path no_region = write_text(dir / "no_region.toml", text);
  EXPECT_EQ(run_millsim({"check", no_region.string(), "--set", from}).exit_code, 0);
  for (const auto& c : cases) {
    std::vector<std::string> args{"run", no_region.string(), "--out", (dir / "refused").string(), "--quiet"};
    for (const auto& s : c.sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    const ProcessResult r = run_millsim(args);
    EXPECT_EQ(r.exit_code, 2) << c.key << ": " << r.err;
    EXPECT_NE(r.err.find(c.key), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.problem), std::string::npos) << r.err;
    // Nothing is written (the check of --out leaves no directory either).
    EXPECT_FALSE(fs::exists(dir / "refused")) << c.key;
  }
  // A scene without the saved particles' material.
  text = slurp(small_bed());
  for (std::size_t at = text.find("bead"); at != std::string::npos; at = text.find("bead", at)) text.replace(at, 4, "glass");
  const fs::path renamed = write_text(dir / "renamed.toml", text);
  const ProcessResult r = run_millsim({"run", renamed.string(), "--out", (dir / "refused").string(), "--quiet", "--set", from});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("particles.restart_from"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("material 'bead'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "refused")) << "nothing is written";
}

}  // namespace
}  // namespace millsim::testing
