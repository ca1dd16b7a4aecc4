#pragma once
// CHOLMOD, and with it the BLAS and LAPACK under its supernodal
// factorisation, loaded (dlopen) the first time a pressure system is
// factorised instead of linked into the executable, so that a run of the
// grinding media alone never maps them: OpenBLAS, LAPACK, libgfortran, METIS
// and the rest are about 3 MB of resident pages once loaded, most of it the
// relocations and symbol tables the loader reads, which at 1e5 beads is 30
// bytes per particle (docs/performance.md, Memory). A fluid run loads it as
// it starts (run/fluid_run), so that a machine without it says so before
// the first step.

#include <cholmod.h>

namespace millsim::pfem {

// The entry points the pressure solve calls, with the header's own types.
struct CholmodLibrary {
  decltype(&cholmod_start) start;
  decltype(&cholmod_finish) finish;
  decltype(&cholmod_analyze) analyze;
  decltype(&cholmod_factorize) factorize;
  decltype(&cholmod_solve) solve;
  decltype(&cholmod_free_factor) free_factor;
  decltype(&cholmod_free_dense) free_dense;
  void* handle;  // the loaded library, whose dependencies include the BLAS (blas_threads.cpp)
};

// Loads the library on the first call (once, thread-safe): the shared
// object of the header's major version, libcholmod.so.N, so that the
// structures built here have the layout the library reads. Throws
// std::runtime_error with the loader's reason if it cannot be loaded or
// lacks one of the entry points.
const CholmodLibrary& cholmod_library();

// Whether cholmod_library() has loaded it in this process.
bool cholmod_library_loaded();

}  // namespace millsim::pfem
