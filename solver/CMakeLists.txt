# Orchestration: scene files, the run loop, host/device transfers, outputs and
# the millsim executable.
add_library(millsim_solver STATIC
  app/cli.cpp
  build_info.cpp
  coupling/dem_tables.cpp
  coupling/mesh_upload.cpp
  coupling/particle_transfer.cpp
  dem/dem_model.cpp
  dem/insertion.cpp
  dem/mesh_parts.cpp
  dem/saved_bed.cpp
  pfem/algebraic_multigrid.cpp
  pfem/blas_threads.cpp
  pfem/cholmod_library.cpp
  pfem/fluid_box.cpp
  pfem/fluid_domain.cpp
  pfem/fractional_step.cpp
  pfem/laplace_system.cpp
  pfem/revolved_chamber.cpp
  pfem/wall_load.cpp
  errors.cpp
  io/atomic_file.cpp
  io/hdf5_file.cpp
  io/results_writer.cpp
  io/spectrum_output.cpp
  io/timeseries_writer.cpp
  run/fluid_run.cpp
  run/interruption.cpp
  run/phase_timers.cpp
  run/power_meter.cpp
  run/progress_meter.cpp
  run/simulation.cpp
  run/world.cpp
  scene/did_you_mean.cpp
  scene/scene.cpp
  scene/scene_fluid.cpp
  scene/scene_schema.cpp
  scene/scene_text.cpp
  scene/scene_validation.cpp
)
target_include_directories(millsim_solver PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(millsim_solver SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS} ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(millsim_solver
  PUBLIC millsim_kernels millsim_geometry ${HDF5_C_LIBRARIES}
  PRIVATE ${CMAKE_DL_LIBS} toml11::toml11 nlohmann_json::nlohmann_json CLI11::CLI11 millsim_warnings)
target_compile_definitions(millsim_solver PRIVATE
  MILLSIM_VERSION="${PROJECT_VERSION}"
  MILLSIM_BUILD_TYPE="$<IF:$<BOOL:${CMAKE_BUILD_TYPE}>,${CMAKE_BUILD_TYPE},unspecified>")

add_executable(millsim app/main.cpp)
target_link_libraries(millsim PRIVATE millsim_solver millsim_warnings)
