find_package(GTest REQUIRED)
include(GoogleTest)

add_library(millsim_test_main STATIC test_main.cpp)
target_link_libraries(millsim_test_main PUBLIC GTest::gtest millsim_kernels PRIVATE millsim_warnings)

# The tests are listed by running each binary. With a CUDA Kokkos that needs
# a GPU, so it is left to ctest (PRE_TEST), not done after the link: the
# device build then also completes on a machine without one.
if(Kokkos_ENABLE_CUDA)
  set(millsim_test_discovery PRE_TEST)
else()
  set(millsim_test_discovery POST_BUILD)
endif()

# millsim_test(NAME LABEL SOURCES...): one GoogleTest binary, each of its
# tests a CTest test carrying LABEL (unit, verification or slow).
function(millsim_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE millsim_test_main millsim_solver millsim_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    MILLSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MILLSIM_EXECUTABLE="$<TARGET_FILE:millsim>"
    MILLSIM_TEST_VERSION="${PROJECT_VERSION}")
  add_dependencies(${name} millsim)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60 DISCOVERY_MODE ${millsim_test_discovery})
endfunction()

millsim_test(kernels_unit_tests unit kernels/contact_forces_test.cpp kernels/contact_lanes_test.cpp kernels/contact_search_test.cpp kernels/linear_contact_test.cpp kernels/ordered_sum_test.cpp kernels/particle_growth_test.cpp kernels/state_diagnostics_test.cpp kernels/state_gather_test.cpp)
millsim_test(kernels_verification_tests verification kernels/motion_integration_test.cpp)
millsim_test(geometry_unit_tests unit geometry/alpha_mesh_test.cpp geometry/box_mesh_test.cpp geometry/hig5_mill_test.cpp geometry/stl_file_test.cpp geometry/tetrahedra_locator_test.cpp)
millsim_test(solver_unit_tests unit
  solver/atomic_file_test.cpp
  solver/fluid_threads_test.cpp
  solver/insertion_test.cpp
  solver/mesh_upload_test.cpp
  solver/results_writer_test.cpp
  solver/revolved_chamber_test.cpp
  solver/scene_reference_test.cpp
  solver/scene_validation_test.cpp)
millsim_test(cli_tests unit app/cli_test.cpp app/stopped_run_test.cpp app/run_directory_test.cpp)
millsim_test(cli_verification_tests verification app/ballistic_run_test.cpp app/demo_run_test.cpp app/fluid_run_test.cpp app/growth_test.cpp app/mill_run_test.cpp app/reproducibility_test.cpp
  app/restart_test.cpp)
millsim_test(dem_verification_tests verification
  verification/chung_ooi_test.cpp
  verification/conservation_test.cpp
  verification/contact_law_test.cpp
  verification/friction_test.cpp
  verification/mesh_wall_test.cpp)
millsim_test(pfem_verification_tests verification verification/algebraic_multigrid_test.cpp verification/channel_flow_test.cpp verification/fluid_domain_test.cpp verification/hydrostatic_test.cpp
  verification/pipe_flow_test.cpp
  verification/laplace_system_test.cpp
  verification/taylor_couette_test.cpp)
