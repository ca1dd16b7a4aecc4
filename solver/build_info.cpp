#include "build_info.hpp"

#include "geometry/library_versions.hpp"
#include "kernels/types.hpp"

#include <cholmod.h>
#include <hdf5.h>

namespace millsim {

std::string millsim_version() { return MILLSIM_VERSION; }
std::string build_type() { return MILLSIM_BUILD_TYPE; }

std::vector<std::pair<std::string, std::string>> build_features()
{
  std::vector<std::pair<std::string, std::string>> features;
  std::string backends;
#if defined(KOKKOS_ENABLE_SERIAL)
  backends += " Serial";
#endif
#if defined(KOKKOS_ENABLE_OPENMP)
  backends += " OpenMP";
#endif
#if defined(KOKKOS_ENABLE_CUDA)
  backends += " Cuda";
#endif
#if defined(KOKKOS_ENABLE_HIP)
  backends += " HIP";
#endif
  features.emplace_back("Kokkos backends", backends.empty() ? "none" : backends.substr(1));
  features.emplace_back("CGAL", geometry::cgal_version());
  features.emplace_back("CHOLMOD", std::to_string(CHOLMOD_MAIN_VERSION) + "." + std::to_string(CHOLMOD_SUB_VERSION) + "." +
                                       std::to_string(CHOLMOD_SUBSUB_VERSION));
  features.emplace_back("HDF5", std::to_string(H5_VERS_MAJOR) + "." + std::to_string(H5_VERS_MINOR) + "." + std::to_string(H5_VERS_RELEASE));
#if defined(__SANITIZE_ADDRESS__)
  features.emplace_back("sanitizers", "AddressSanitizer, UndefinedBehaviorSanitizer");
#endif
  return features;
}

}  // namespace millsim
