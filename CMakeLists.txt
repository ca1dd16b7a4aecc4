cmake_minimum_required(VERSION 3.21)
project(millsim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Which Kokkos execution space the particle kernels run on. "Default" takes
# Kokkos' default (the most parallel backend it was built with, e.g. CUDA or
# OpenMP); Serial and OpenMP pin it, so one Kokkos install serves both builds.
set(MILLSIM_EXECUTION_SPACE "Default" CACHE STRING "Kokkos execution space: Default, Serial, OpenMP")
set_property(CACHE MILLSIM_EXECUTION_SPACE PROPERTY STRINGS Default Serial OpenMP)
option(MILLSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MILLSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MILLSIM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# Code for the instruction set of the building machine (AVX2/AVX-512, FMA):
# about 15% faster contact kernels here (docs/performance.md). Off for the
# "Default" space, whose host may not be the machine that runs it.
if(MILLSIM_EXECUTION_SPACE STREQUAL "Default")
  set(_millsim_native_default OFF)
else()
  set(_millsim_native_default ON)
endif()
option(MILLSIM_NATIVE "Compile for the building machine's CPU (-march=native)" ${_millsim_native_default})

# scripts/setup records where it installed Kokkos; an explicit Kokkos_ROOT
# (or a Kokkos on the default search path, e.g. a user's CUDA build) wins.
if(NOT Kokkos_ROOT AND NOT DEFINED ENV{Kokkos_ROOT} AND EXISTS "${CMAKE_SOURCE_DIR}/build/kokkos-prefix")
  file(STRINGS "${CMAKE_SOURCE_DIR}/build/kokkos-prefix" _millsim_kokkos_prefix LIMIT_COUNT 1)
  set(Kokkos_ROOT "${_millsim_kokkos_prefix}")
endif()
find_package(Kokkos 3.4 CONFIG REQUIRED)
if(MILLSIM_EXECUTION_SPACE STREQUAL "OpenMP")
  kokkos_check(DEVICES OpenMP)
elseif(MILLSIM_EXECUTION_SPACE STREQUAL "Serial")
  kokkos_check(DEVICES Serial)
elseif(NOT MILLSIM_EXECUTION_SPACE STREQUAL "Default")
  message(FATAL_ERROR "MILLSIM_EXECUTION_SPACE must be Default, Serial or OpenMP, not '${MILLSIM_EXECUTION_SPACE}'")
endif()
# Kokkos 5 needs C++20 (its target would raise the standard silently; say it).
if(Kokkos_VERSION VERSION_GREATER_EQUAL 5.0)
  set(CMAKE_CXX_STANDARD 20)
endif()
# The kernels are KOKKOS_LAMBDAs: a CUDA Kokkos before 4.1 compiles them only
# with its lambda option on (from 4.1 it is always on, and the option is gone).
if(Kokkos_ENABLE_CUDA AND Kokkos_VERSION VERSION_LESS 4.1)
  kokkos_check(OPTIONS CUDA_LAMBDA RETURN_VALUE _millsim_cuda_lambda)
  if(NOT _millsim_cuda_lambda)
    message(FATAL_ERROR "The Kokkos ${Kokkos_VERSION} in ${Kokkos_DIR} has CUDA without lambdas: rebuild it with "
                        "-DKokkos_ENABLE_CUDA_LAMBDA=ON, or use a Kokkos >= 4.1 (docs/development.md)")
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
# Parallel Delaunay (PFEM remeshing) when TBB is there; sequential otherwise.
find_package(TBB QUIET)
include(CGAL_TBB_support)
# HDF5 linked statically where its static library is installed (Debian's
# libhdf5-dev has one): the shared library needs libcurl for its S3 driver,
# which millsim never uses, and with it 29 more libraries (TLS, Kerberos,
# LDAP, ...) in every process, 6.6 MB resident (docs/performance.md, Memory).
# --as-needed then leaves those out of the executables.
option(MILLSIM_STATIC_HDF5 "Link HDF5 statically when its static library is installed" ON)
if(MILLSIM_STATIC_HDF5)
  if(HDF5_C_LIBRARY_hdf5 AND NOT HDF5_C_LIBRARY_hdf5 MATCHES "\\.a$")
    unset(HDF5_C_LIBRARY_hdf5 CACHE)  # found shared by an earlier configure: look again
  endif()
  set(HDF5_USE_STATIC_LIBRARIES ON)
  find_package(HDF5 QUIET COMPONENTS C)
  if(NOT HDF5_FOUND)
    message(STATUS "No static HDF5 library: linking the shared one")
    unset(HDF5_USE_STATIC_LIBRARIES)
    unset(HDF5_C_LIBRARY_hdf5 CACHE)
  endif()
endif()
if(NOT HDF5_FOUND)
  find_package(HDF5 REQUIRED COMPONENTS C)
endif()
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_link_options(LINKER:--as-needed)
endif()
find_package(toml11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
# CHOLMOD is not linked: solver/pfem/cholmod_library.cpp loads its shared
# object when a pressure system is first factorised. Found here so that a
# machine without it fails at configure time, not in a fluid run.
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)

# Warnings apply to project code only (third-party headers come in as SYSTEM).
add_library(millsim_warnings INTERFACE)
target_compile_options(millsim_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(MILLSIM_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native MILLSIM_HAVE_MARCH_NATIVE)
  if(MILLSIM_HAVE_MARCH_NATIVE)
    target_compile_options(millsim_warnings INTERFACE -march=native)
  endif()
endif()
if(MILLSIM_SANITIZE)
  target_compile_options(millsim_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(millsim_warnings INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(kernels)
add_subdirectory(geometry)
add_subdirectory(solver)

if(MILLSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MILLSIM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
