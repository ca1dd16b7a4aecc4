// Google Benchmark main that brackets the run with Kokkos initialise/finalise
// (threads from OMP_NUM_THREADS, as in a real run).

#include "kernels/types.hpp"

#include <benchmark/benchmark.h>

int main(int argc, char** argv)
{
  millsim::initialize_kokkos(0);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("execution_space", millsim::execution_space_name());
  benchmark::AddCustomContext("threads", std::to_string(millsim::execution_space_concurrency()));
  benchmark::AddCustomContext("kokkos_version", millsim::kokkos_version_string());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  Kokkos::finalize();
  return 0;
}
