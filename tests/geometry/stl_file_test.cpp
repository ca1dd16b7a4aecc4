// STL import: binary and ASCII files read back the triangles written,
// vertices are welded, and each malformed file gives an error that names the
// file and the problem.

#include "geometry/box_mesh.hpp"
#include "geometry/stl_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace millsim::geometry {
namespace {

namespace fs = std::filesystem;

class StlFile : public ::testing::Test {
protected:
  void SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("millsim_stl_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text)
  {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  // The message of the MeshFileError that reading `path` throws.
  static std::string error_of(const std::string& path, double scale = 1)
  {
    try {
      read_stl(path, scale, "part");
    } catch (const MeshFileError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

const char* ascii_tetrahedron = R"(solid tet
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 0 1
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0 1
  vertex 0 1 0
 endloop
endfacet
facet normal 1 1 1
 outer loop
  vertex 1 0 0
  vertex 0 1 0
  vertex 0 0 1
 endloop
endfacet
endsolid tet
)";

TEST_F(StlFile, BinaryRoundTripKeepsTrianglesAndWeldsVertices)
{
  const TriangleMesh box = make_box_mesh("box", {0, 0, 0}, {0.1, 0.2, 0.3});
  const std::string path = (dir_ / "box.stl").string();
  write_binary_stl(path, box);
  const TriangleMesh back = read_stl(path, 1.0, "casing");
  EXPECT_EQ(back.name, "casing");
  EXPECT_EQ(back.triangles.size(), 12u);
  EXPECT_EQ(back.vertices.size(), 8u);  // 36 corners in the file, 8 distinct
  EXPECT_NEAR(back.surface_area(), box.surface_area(), 1e-7 * box.surface_area());  // float coordinates in the file
}

TEST_F(StlFile, AsciiWithScale)
{
  const TriangleMesh tet = read_stl(write("tet.stl", ascii_tetrahedron), 0.01, "tet");  // cm → m
  EXPECT_EQ(tet.triangles.size(), 4u);
  EXPECT_EQ(tet.vertices.size(), 4u);
  // ASCII numbers are read and scaled in double: the four triangles' area
  // (2.4e-4 m²) carries a few roundings, ~1e-19 m²; 1e-15 m² (4e-12 relative)
  // is a wide margin over that, yet 1e4 below what float coordinates (as in
  // a binary file, 6e-8 relative each) would give.
  EXPECT_NEAR(tet.surface_area(), 1e-4 * (1.5 + std::sqrt(3.0) / 2), 1e-15);
}

TEST_F(StlFile, EachMalformedFileNamesItsProblem)
{
  EXPECT_NE(error_of((dir_ / "missing.stl").string()).find("cannot open"), std::string::npos);
  EXPECT_NE(error_of(write("empty.stl", "")).find("empty"), std::string::npos);
  EXPECT_NE(error_of(write("none.stl", "solid x\nendsolid x\n")).find("no triangles"), std::string::npos);
  EXPECT_NE(error_of(write("bad.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n")).find("line 4"), std::string::npos);
  std::string truncated(84 + 50, '\0');
  truncated[80] = 2;  // announces 2 triangles, holds 1
  EXPECT_NE(error_of(write("short.stl", truncated)).find("truncated"), std::string::npos);
  std::string flipped = ascii_tetrahedron;
  flipped.replace(flipped.find("vertex 0 1 0\n  vertex 1 0 0"), 26, "vertex 1 0 0\n  vertex 0 1 0");
  EXPECT_NE(error_of(write("flipped.stl", flipped)).find("winding"), std::string::npos);
  const std::string scaled = error_of(write("mm.stl", ascii_tetrahedron), 1000);  // 1000 m across
  EXPECT_NE(scaled.find("scale"), std::string::npos);
  EXPECT_NE(scaled.find("mm.stl"), std::string::npos);
  const std::string degenerate = std::string("solid d\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 2 0 0\nendloop\nendfacet\nendsolid\n");
  EXPECT_NE(error_of(write("line.stl", degenerate)).find("zero area"), std::string::npos);
}

}  // namespace
}  // namespace millsim::geometry
