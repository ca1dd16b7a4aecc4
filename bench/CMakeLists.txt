find_package(benchmark REQUIRED)

add_library(millsim_bench_main STATIC bench_main.cpp)
target_link_libraries(millsim_bench_main PUBLIC benchmark::benchmark millsim_kernels PRIVATE millsim_warnings)

# One Google Benchmark program per kernel family; bench/run runs them all.
function(millsim_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE millsim_bench_main millsim_solver millsim_warnings)
endfunction()

millsim_benchmark(bench_motion_integration motion_integration_bench.cpp)
millsim_benchmark(bench_contact contact_bench.cpp)
millsim_benchmark(bench_mesh_contact mesh_contact_bench.cpp)
millsim_benchmark(bench_alpha_mesh alpha_mesh_bench.cpp)
millsim_benchmark(bench_fluid_step fluid_step_bench.cpp)

# Accuracy studies: plain programs that print CSV (bench/accuracy/run*).
function(millsim_study name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE millsim_solver millsim_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
endfunction()

millsim_study(time_step_study accuracy/time_step_study.cpp)
millsim_study(oblique_impact_study accuracy/oblique_impact_study.cpp)
millsim_study(dam_break_study accuracy/dam_break_study.cpp)
millsim_study(channel_startup_study accuracy/channel_startup_study.cpp)
millsim_study(fluid_power_study mill/fluid_power_study.cpp)
