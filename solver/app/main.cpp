#include "cli.hpp"

#include <unistd.h>

#include <iostream>

int main(int argc, char** argv)
{
  const millsim::app::CliEnvironment env{std::cout, std::cerr, ::isatty(STDERR_FILENO) == 1, true};
  return millsim::app::run_cli(argc, argv, env);
}
