// GoogleTest main for every millsim test binary: Kokkos is initialised once
// (threads from OMP_NUM_THREADS, as in a real run) and finalised at exit.

#include "kernels/types.hpp"

#include <gtest/gtest.h>

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  millsim::initialize_kokkos(0);
  const int result = RUN_ALL_TESTS();
  Kokkos::finalize();
  return result;
}
