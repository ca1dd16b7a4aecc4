#include "blas_threads.hpp"

#include "cholmod_library.hpp"

#include <dlfcn.h>

namespace millsim::pfem {

namespace {

// Looked up among CHOLMOD's dependencies (loaded here if they are not yet):
// libblas.so.3 is one of them, so OpenBLAS, when it is the one installed, is
// there.
template <class Function>
Function* openblas(const char* name)
{
  return reinterpret_cast<Function*>(dlsym(cholmod_library().handle, name));
}

}  // namespace

bool set_blas_threads(int threads)
{
  static auto* const set = openblas<void(int)>("openblas_set_num_threads");
  if (!set) return false;
  set(threads < 1 ? 1 : threads);
  return true;
}

int blas_threads()
{
  static auto* const get = openblas<int()>("openblas_get_num_threads");
  return get ? get() : 0;
}

}  // namespace millsim::pfem
