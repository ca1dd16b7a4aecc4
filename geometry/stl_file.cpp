#include "stl_file.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace millsim::geometry {

namespace {

using Corners = std::array<Eigen::Vector3d, 3>;

[[noreturn]] void fail(const std::string& path, const std::string& problem) { throw MeshFileError(path + ": " + problem); }

std::vector<Corners> read_ascii(const std::string& path, const std::string& text)
{
  std::vector<Corners> triangles;
  std::istringstream in(text);
  std::string line;
  int line_number = 0, corner = 0;
  Corners current;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream words(line);
    std::string word;
    if (!(words >> word)) continue;
    if (word == "vertex") {
      if (corner == 3) fail(path, "line " + std::to_string(line_number) + ": a facet with more than 3 vertices");
      double x, y, z;
      if (!(words >> x >> y >> z)) fail(path, "line " + std::to_string(line_number) + ": expected 'vertex X Y Z' with three numbers");
      current[corner++] = Eigen::Vector3d(x, y, z);
    } else if (word == "endfacet") {
      if (corner != 3) fail(path, "line " + std::to_string(line_number) + ": a facet with " + std::to_string(corner) + " vertices, expected 3");
      triangles.push_back(current);
      corner = 0;
    } else if (word != "solid" && word != "facet" && word != "outer" && word != "endloop" && word != "endsolid") {
      fail(path, "line " + std::to_string(line_number) + ": unexpected '" + word + "' in an ASCII STL file");
    }
  }
  if (corner != 0) fail(path, "the file ends inside a facet");
  return triangles;
}

std::vector<Corners> read_binary(const std::string& path, const std::string& bytes)
{
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, 4);
  const std::size_t expected = 84 + 50 * static_cast<std::size_t>(count);
  if (bytes.size() != expected)
    fail(path, "binary STL header announces " + std::to_string(count) + " triangles (" + std::to_string(expected) + " bytes) but the file has " +
                   std::to_string(bytes.size()) + " bytes (truncated or not an STL file)");
  std::vector<Corners> triangles(count);
  for (std::uint32_t t = 0; t < count; ++t) {
    const char* record = bytes.data() + 84 + 50 * static_cast<std::size_t>(t) + 12;  // after the facet normal
    for (int k = 0; k < 3; ++k) {
      float xyz[3];
      std::memcpy(xyz, record + 12 * k, 12);
      triangles[t][k] = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
    }
  }
  return triangles;
}

}  // namespace

TriangleMesh read_stl(const std::string& path, double scale, const std::string& name)
{
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open the file");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) fail(path, "the file is empty");

  // A binary file may also begin with "solid": it is ASCII only if its size
  // does not match a binary layout and it has facets.
  bool binary = bytes.size() >= 84;
  if (binary) {
    std::uint32_t count = 0;
    std::memcpy(&count, bytes.data() + 80, 4);
    binary = bytes.size() == 84 + 50 * static_cast<std::size_t>(count) || bytes.compare(0, 5, "solid") != 0;
  }
  const std::vector<Corners> corners = binary ? read_binary(path, bytes) : read_ascii(path, bytes);
  if (corners.empty()) fail(path, "no triangles");

  TriangleMesh mesh;
  mesh.name = name;
  std::map<std::array<double, 3>, int> ids;
  Eigen::Vector3d lower = Eigen::Vector3d::Constant(1e300), upper = Eigen::Vector3d::Constant(-1e300);
  for (std::size_t t = 0; t < corners.size(); ++t) {
    std::array<int, 3> triangle;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = scale * corners[t][k];
      if (!p.allFinite()) fail(path, "triangle " + std::to_string(t) + " has a coordinate that is not a finite number");
      const auto [it, added] = ids.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, static_cast<int>(mesh.vertices.size()));
      if (added) mesh.vertices.push_back(p);
      triangle[k] = it->second;
      lower = lower.cwiseMin(p);
      upper = upper.cwiseMax(p);
    }
    const Eigen::Vector3d& a = mesh.vertices[triangle[0]];
    if (!((mesh.vertices[triangle[1]] - a).cross(mesh.vertices[triangle[2]] - a).norm() > 0))
      fail(path, "triangle " + std::to_string(t) + " has zero area (two corners coincide or all three are on a line)");
    mesh.triangles.push_back(triangle);
  }

  // Every edge in at most two triangles, traversed in opposite directions by
  // the two (one consistent winding, so the normals all face the same side).
  std::map<std::pair<int, int>, int> directed;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      if (directed.count({a, b}))
        fail(path, "triangles " + std::to_string(directed[{a, b}]) + " and " + std::to_string(t) +
                       " run along one edge in the same direction: the winding (normal side) is inconsistent, or the edge has more than two triangles");
      directed[{a, b}] = static_cast<int>(t);
    }

  const double size = (upper - lower).maxCoeff();
  if (size > 100 || size < 1e-3) {
    std::ostringstream extent;
    extent << size;
    fail(path, "the part is " + extent.str() + " m across after scaling by " + std::to_string(scale) +
                   ": expected 1 mm to 100 m (a file in millimetres needs scale = 0.001)");
  }
  return mesh;
}

void write_binary_stl(const std::string& path, const TriangleMesh& mesh)
{
  std::ofstream out(path, std::ios::binary);
  if (!out) throw MeshFileError(path + ": cannot write the file");
  char header[80] = {};
  std::snprintf(header, sizeof header, "millsim %s", mesh.name.c_str());
  out.write(header, 80);
  const std::uint32_t count = static_cast<std::uint32_t>(mesh.triangles.size());
  out.write(reinterpret_cast<const char*>(&count), 4);
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d n = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).normalized();
    float record[12] = {static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())};
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) record[3 + 3 * k + d] = static_cast<float>(mesh.vertices[t[k]][d]);
    out.write(reinterpret_cast<const char*>(record), sizeof record);
    const std::uint16_t attributes = 0;
    out.write(reinterpret_cast<const char*>(&attributes), 2);
  }
  if (!out) throw MeshFileError(path + ": write failed");
}

}  // namespace millsim::geometry
