#pragma once
// What this millsim binary is: version, build type and the libraries and
// backends it was built with (`millsim info`, summary.json).

#include <string>
#include <utility>
#include <vector>

namespace millsim {

std::string millsim_version();
std::string build_type();
// (name, description) pairs, e.g. ("Kokkos", "3.4.1, execution space OpenMP, 2 threads").
std::vector<std::pair<std::string, std::string>> build_features();

}  // namespace millsim
