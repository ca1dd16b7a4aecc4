# Device code only: Kokkos and <cmath>, nothing from geometry/ or solver/.
add_library(millsim_kernels STATIC
  contact_forces.cpp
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
