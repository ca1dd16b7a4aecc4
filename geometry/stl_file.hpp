#pragma once
// STL files (ASCII and binary) as triangle meshes, with the checks a mill
// part needs before it is used: at least one triangle, finite coordinates,
// no zero-area triangle, no edge shared by more than two triangles, the
// triangles on each side of an edge wound consistently, and a size that
// looks like metres after scaling.

#include "triangle_mesh.hpp"

#include <stdexcept>
#include <string>

namespace millsim::geometry {

// What is wrong with a mesh file; the message names the file and the problem.
class MeshFileError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// Reads `path`, multiplies every coordinate by `scale` (file units → m,
// e.g. 1e-3 for millimetres) and welds repeated vertices. `name` becomes the
// mesh's name. Throws MeshFileError.
TriangleMesh read_stl(const std::string& path, double scale, const std::string& name);

// Writes a binary STL (for tests and for exporting generated parts).
void write_binary_stl(const std::string& path, const TriangleMesh& mesh);

}  // namespace millsim::geometry
