// results.h5 / results.xdmf structure, read back with the HDF5 library: one
// group per output time in results.h5 (an external link to the frame file),
// datasets of the right shape and values, and an XDMF file whose every data
// reference names an existing dataset of the stated shape and type.

#include "solver/io/hdf5_file.hpp"
#include "solver/io/results_writer.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace millsim::io {
namespace {

namespace fs = std::filesystem;

ResultsFrame test_frame(int index)
{
  ResultsFrame frame;
  frame.time = 0.5 * index;
  frame.step = 100 * index;
  PointSet points;
  points.name = "particles";
  const int n = 4 + index;  // the count may change between frames
  for (int i = 0; i < n; ++i) points.positions.insert(points.positions.end(), {1.0 * i, 2.0 * index, -1.0});
  points.point_fields.push_back({"radius", "m", 1, std::vector<double>(n, 1e-3), {}, {}});
  // Velocity is deferred (filled only while written), as the particle fields
  // of a run are.
  Field velocity{"velocity", "m/s", 3, {}, {}, {}};
  velocity.rows = static_cast<std::size_t>(n);
  velocity.fill_rows = [](std::size_t, std::size_t count, Field& out) { out.values.assign(3 * count, 0.25); };
  points.point_fields.push_back(velocity);
  points.point_fields.push_back({"id", "-", 1, {}, std::vector<std::int32_t>(n, 7), {}});
  frame.point_sets.push_back(points);
  MeshSnapshot mesh;
  mesh.name = "casing";
  mesh.vertices = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
  mesh.triangles = {0, 1, 2, 1, 3, 2};
  mesh.cell_fields.push_back({"wear_depth", "m", 1, {1e-9 * index, 2e-9 * index}, {}, {}});
  frame.meshes.push_back(mesh);
  return frame;
}

std::string read_file(const fs::path& path)
{
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Opening and closing tags nest properly (a minimal well-formedness check).
bool tags_balance(const std::string& xml)
{
  std::vector<std::string> open;
  const std::regex tag("<(/?)([A-Za-z]+)[^>]*?(/?)>");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), tag); it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[2];
    if ((*it)[1] == "/") {
      if (open.empty() || open.back() != name) return false;
      open.pop_back();
    } else if ((*it)[3] != "/") {
      open.push_back(name);
    }
  }
  return open.empty();
}

class ResultsWriterTest : public ::testing::Test {
protected:
  void SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("millsim_results_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    ResultsWriter writer(dir_, "test-version");
    for (int i = 0; i < 3; ++i) writer.write(test_frame(i));
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ResultsWriterTest, ResultsFileHasOneGroupPerOutputTime)
{
  // Open from another working directory: the links must resolve relative to
  // results.h5, not to where the reader happens to run.
  const fs::path previous = fs::current_path();
  fs::current_path(fs::temp_directory_path());
  Hdf5Handle file = open_hdf5_file((dir_ / "results.h5").string());
  EXPECT_EQ(read_string_attribute(file.id(), "millsim_version"), "test-version");
  EXPECT_EQ(read_real_dataset(file.id(), "time"), (std::vector<double>{0.0, 0.5, 1.0}));
  for (int i = 0; i < 3; ++i) {
    char group[32];
    std::snprintf(group, sizeof group, "frames/%06d", i);
    Hdf5Handle frame(H5Gopen2(file.id(), group, H5P_DEFAULT), H5Gclose, std::string("open ") + group);
    EXPECT_EQ(read_real_attribute(frame.id(), "time"), 0.5 * i);
    const hsize_t n = 4 + i;
    EXPECT_EQ(dataset_shape(frame.id(), "particles/position"), (std::vector<hsize_t>{n, 3}));
    EXPECT_EQ(dataset_shape(frame.id(), "particles/radius"), (std::vector<hsize_t>{n}));
    EXPECT_EQ(dataset_shape(frame.id(), "meshes/casing/triangles"), (std::vector<hsize_t>{2, 3}));
    const auto positions = read_real_dataset(frame.id(), "particles/position");
    EXPECT_EQ(positions[3 * (n - 1)], n - 1.0);
    EXPECT_EQ(positions[1], 2.0 * i);
    EXPECT_EQ(read_real_dataset(frame.id(), "particles/velocity"), std::vector<double>(3 * n, 0.25));
    EXPECT_EQ(read_real_dataset(frame.id(), "meshes/casing/wear_depth"), (std::vector<double>{1e-9 * i, 2e-9 * i}));
    Hdf5Handle position(H5Dopen2(frame.id(), "particles/position", H5P_DEFAULT), H5Dclose, "open position");
    EXPECT_EQ(read_string_attribute(position.id(), "unit"), "m");
  }
  fs::current_path(previous);
}

// A point set larger than a block, every field deferred (as a run's
// particles are): each row is written once, in its place, from blocks of at
// most frame_block_rows rows produced in order, so a frame holds one block.
TEST(ResultsWriterBlocks, DeferredFieldsAreWrittenBlockByBlockInTheirRows)
{
  const std::size_t n = 2 * frame_block_rows + 123;  // two full blocks and a part
  std::size_t next = 0, largest = 0;  // the position field's blocks
  PointSet points;
  points.name = "particles";
  points.deferred_positions.components = 3;
  points.deferred_positions.rows = n;
  points.deferred_positions.fill_rows = [&](std::size_t first, std::size_t count, Field& out) {
    EXPECT_EQ(first, next);  // in order, none twice, none left out
    next = first + count;
    largest = std::max(largest, count);
    for (std::size_t i = first; i < first + count; ++i) out.values.insert(out.values.end(), {1.0 * i, -2.0 * i, 0.5});
  };
  Field id{"id", "-", 1, {}, {}, {}};
  id.rows = n;
  id.integer = true;
  id.fill_rows = [](std::size_t first, std::size_t count, Field& out) {
    for (std::size_t i = first; i < first + count; ++i) out.integers.push_back(static_cast<std::int32_t>(n - 1 - i));
  };
  points.point_fields.push_back(id);
  ResultsFrame frame;
  frame.point_sets.push_back(points);
  const fs::path dir = fs::temp_directory_path() / ("millsim_blocks_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ResultsWriter(dir, "test-version").write(frame);
  EXPECT_EQ(next, n);
  EXPECT_EQ(largest, frame_block_rows);

  Hdf5Handle file = open_hdf5_file((dir / "frames/frame_000000.h5").string());
  EXPECT_EQ(dataset_shape(file.id(), "particles/position"), (std::vector<hsize_t>{n, 3}));
  const auto x = read_real_dataset(file.id(), "particles/position");
  const auto ids = read_real_dataset(file.id(), "particles/id");
  const auto vertex = read_real_dataset(file.id(), "particles/connectivity");
  ASSERT_EQ(x.size(), 3 * n);
  ASSERT_EQ(ids.size(), n);
  ASSERT_EQ(vertex.size(), n);
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < n; ++i)
    wrong += x[3 * i] != 1.0 * i || x[3 * i + 1] != -2.0 * i || x[3 * i + 2] != 0.5 || ids[i] != static_cast<double>(n - 1 - i) ||
             vertex[i] != static_cast<double>(i);
  EXPECT_EQ(wrong, 0u);
  Hdf5Handle position(H5Dopen2(file.id(), "particles/position", H5P_DEFAULT), H5Dclose, "open position");
  EXPECT_EQ(read_string_attribute(position.id(), "unit"), "m");
  EXPECT_NE(read_file(dir / "results.xdmf").find("Dimensions=\"" + std::to_string(n) + " 3\""), std::string::npos);
  fs::remove_all(dir);
}

TEST_F(ResultsWriterTest, XdmfReferencesExistingDatasetsOfTheStatedShape)
{
  const std::string xdmf = read_file(dir_ / "results.xdmf");
  EXPECT_TRUE(tags_balance(xdmf));
  EXPECT_NE(xdmf.find("CollectionType=\"Temporal\""), std::string::npos);
  const std::regex time("<Time Value=\"([^\"]+)\"/>");
  std::vector<double> times;
  for (auto it = std::sregex_iterator(xdmf.begin(), xdmf.end(), time); it != std::sregex_iterator(); ++it)
    times.push_back(std::stod((*it)[1]));
  EXPECT_EQ(times, (std::vector<double>{0.0, 0.5, 1.0}));

  const std::regex item("<DataItem Dimensions=\"([0-9 ]+)\" NumberType=\"(Int|Float)\" Precision=\"([48])\" Format=\"HDF\">([^:<]+):([^<]+)</DataItem>");
  int references = 0;
  for (auto it = std::sregex_iterator(xdmf.begin(), xdmf.end(), item); it != std::sregex_iterator(); ++it, ++references) {
    std::vector<hsize_t> dims;
    std::istringstream text((*it)[1]);
    for (hsize_t d; text >> d;) dims.push_back(d);
    const fs::path file = dir_ / std::string((*it)[4]);
    const std::string path = (*it)[5];
    ASSERT_TRUE(fs::exists(file)) << file;
    Hdf5Handle h5 = open_hdf5_file(file.string());
    EXPECT_EQ(dataset_shape(h5.id(), path), dims) << file << ":" << path;
    Hdf5Handle set(H5Dopen2(h5.id(), path.c_str(), H5P_DEFAULT), H5Dclose, "open " + path);
    Hdf5Handle type(H5Dget_type(set.id()), H5Tclose, "type of " + path);
    EXPECT_EQ(H5Tget_class(type.id()), (*it)[2] == "Int" ? H5T_INTEGER : H5T_FLOAT) << path;
    EXPECT_EQ(H5Tget_size(type.id()), std::stoul((*it)[3])) << path;
  }
  // Per frame: particles (connectivity, position, 3 fields) + casing
  // (triangles, vertices, 1 field) = 8 references.
  EXPECT_EQ(references, 24);
}

TEST_F(ResultsWriterTest, NoTemporaryFilesRemain)
{
  for (const auto& entry : fs::recursive_directory_iterator(dir_))
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
}

}  // namespace
}  // namespace millsim::io
