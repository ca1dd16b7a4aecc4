// ordered_sum (kernels/ordered_sum.hpp) against the same sum done by hand
// in index order: bitwise, on whatever threads took the indices.

#include "kernels/ordered_sum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace millsim {
namespace {

// ordered_sum of terms(q) with uneven work per index (up to 4000 square
// roots), so that the threads take the indices in a different split from run
// to run. A free function: nvcc takes no device lambda in a test's body.
double sum_with_uneven_work(const View<double*>& terms)
{
  double sum = -1;
  ordered_sum(
      "test::ordered_sum", static_cast<int>(terms.extent(0)),
      KOKKOS_LAMBDA(const int q, double& acc) {
        double busy = 0;
        for (int k = 0; k < (q * 7919) % 4000; ++k) busy += math::sqrt(static_cast<double>(k));
        acc += terms(q) + 0 * busy;
      },
      sum);
  return sum;
}

TEST(OrderedSum, AddsTheUnitsInIndexOrderWhateverThreadTookThem)
{
  // Terms from 1e-8 to 1e8 with both signs: their double sum changes in the
  // last bits with the grouping, so a reduction that added one thread's
  // share and then the other's (Kokkos' own, on two threads) would differ
  // from the sum in index order, and two runs of it would differ whenever
  // the dynamic schedule split the indices differently.
  constexpr int n = 257;
  std::vector<double> term(n);
  std::uint64_t state = 12345;
  for (int q = 0; q < n; ++q) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;  // Knuth's MMIX generator
    const double unit = static_cast<double>(state >> 11) / 9007199254740992.0;  // [0, 1)
    term[q] = (q % 2 ? -1.0 : 1.0) * std::pow(10.0, -8.0 + 16.0 * unit);
  }
  double expected = 0, magnitude = 0;
  for (int q = 0; q < n; ++q) {
    expected += term[q];
    magnitude += std::fabs(term[q]);
  }

  View<double*> terms("terms", n);
  auto host = Kokkos::create_mirror_view(terms);
  for (int q = 0; q < n; ++q) host(q) = term[q];
  Kokkos::deep_copy(terms, host);
  for (int run = 0; run < 20; ++run) {
    const double sum = sum_with_uneven_work(terms);
    if (Kokkos::SpaceAccessibility<Kokkos::HostSpace, MemorySpace>::accessible) {
      EXPECT_EQ(sum, expected) << "run " << run;  // bitwise: the same additions in the same order
    } else {
      // A GPU's order: any order of n − 1 additions is within (n − 1)·2⁻⁵³·Σ|term|
      // of the exact sum, and so of the hand sum within twice that.
      EXPECT_NEAR(sum, expected, 2 * (n - 1) * std::ldexp(magnitude, -53)) << "run " << run;
    }
  }
}

}  // namespace
}  // namespace millsim
