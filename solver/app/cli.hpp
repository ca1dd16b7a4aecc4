#pragma once
// The millsim command line: run, check, info, scene-reference.
//
// Exit status: 0 success; 2 invalid input (scene file, --set, command line),
// reported before any work starts; 3 numerical failure detected during a run;
// 1 anything else (I/O errors, internal errors).

#include <ostream>

namespace millsim::app {

enum ExitCode { exit_success = 0, exit_other_error = 1, exit_invalid_input = 2, exit_numerical_failure = 3 };

struct CliEnvironment {
  std::ostream& out;
  std::ostream& err;
  bool stderr_is_terminal = false;
  // The real executable initialises and finalises Kokkos around the
  // subcommands that need it; in-process tests run inside their own scope.
  bool manage_kokkos = true;
};

int run_cli(int argc, const char* const* argv, const CliEnvironment& env);

}  // namespace millsim::app
