#include "library_versions.hpp"

#include <CGAL/version.h>

namespace millsim::geometry {

std::string cgal_version() { return CGAL_VERSION_STR; }

}  // namespace millsim::geometry
