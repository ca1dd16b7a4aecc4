#pragma once
#include <string>

namespace millsim::geometry {

// Version of the CGAL headers geometry/ was compiled against (Delaunay and
// alpha shapes live behind this folder's .cpp files).
std::string cgal_version();

}  // namespace millsim::geometry
