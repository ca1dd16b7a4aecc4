#include "cholmod_library.hpp"

#include <dlfcn.h>

#include <atomic>
#include <stdexcept>
#include <string>

namespace millsim::pfem {

namespace {

std::atomic<bool> loaded{false};

// The loader's reason for the last failure, as ": reason" (empty if none).
std::string loader_reason()
{
  const char* why = dlerror();
  return why ? std::string(": ") + why : std::string();
}

template <class Function>
void bind(void* handle, const char* name, Function& into)
{
  into = reinterpret_cast<Function>(dlsym(handle, name));
  if (!into) throw std::runtime_error(std::string("the CHOLMOD library loaded has no ") + name + loader_reason());
}

CholmodLibrary load()
{
  // SuiteSparse gives CHOLMOD's shared object the major version of its
  // header (libcholmod.so.3 for CHOLMOD 3.x); the unversioned name, a
  // development link, is the fallback. RTLD_LOCAL: its symbols (and the
  // BLAS's) stay out of the global scope, reached through the handle only.
  const std::string versioned = "libcholmod.so." + std::to_string(CHOLMOD_MAIN_VERSION);
  CholmodLibrary lib{};
  lib.handle = dlopen(versioned.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib.handle) lib.handle = dlopen("libcholmod.so", RTLD_NOW | RTLD_LOCAL);
  if (!lib.handle)
    throw std::runtime_error("cannot load CHOLMOD (" + versioned + " or libcholmod.so), which the pressure solve needs" +
                             loader_reason() + " (scripts/setup installs it: Debian's libsuitesparse-dev)");
  bind(lib.handle, "cholmod_start", lib.start);
  bind(lib.handle, "cholmod_finish", lib.finish);
  bind(lib.handle, "cholmod_analyze", lib.analyze);
  bind(lib.handle, "cholmod_factorize", lib.factorize);
  bind(lib.handle, "cholmod_solve", lib.solve);
  bind(lib.handle, "cholmod_free_factor", lib.free_factor);
  bind(lib.handle, "cholmod_free_dense", lib.free_dense);
  loaded = true;
  return lib;
}

}  // namespace

const CholmodLibrary& cholmod_library()
{
  static const CholmodLibrary lib = load();
  return lib;
}

bool cholmod_library_loaded()
{
  return loaded;
}

}  // namespace millsim::pfem
