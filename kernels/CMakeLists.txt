# Device code only: Kokkos and <cmath>, nothing from geometry/ or solver/.
add_library(millsim_kernels STATIC
  contact_forces.cpp
  contact_lanes.cpp
  contact_search.cpp
  mesh_contact.cpp
  motion_integration.cpp
  particle_growth.cpp
  state_gather.cpp
  state_diagnostics.cpp
)
target_include_directories(millsim_kernels PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(millsim_kernels PUBLIC Kokkos::kokkos PRIVATE millsim_warnings)
if(MILLSIM_EXECUTION_SPACE STREQUAL "Serial")
  target_compile_definitions(millsim_kernels PUBLIC MILLSIM_EXECUTION_SPACE_SERIAL)
elseif(MILLSIM_EXECUTION_SPACE STREQUAL "OpenMP")
  target_compile_definitions(millsim_kernels PUBLIC MILLSIM_EXECUTION_SPACE_OPENMP)
endif()
# The contact law in vector lanes (contact_lanes.cpp): square roots without
# errno and divisions without traps, so that the loop's selections vectorise;
# -fopenmp-simd honours its `omp simd` without the OpenMP runtime (the Serial
# build). Results are IEEE as before: nothing here reassociates.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(contact_lanes.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-fopenmp-simd")
endif()
