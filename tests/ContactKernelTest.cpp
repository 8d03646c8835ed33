// The contact loop's bond test against the scan it replaces, on the build's backend: the bond row
// held in registers (BondRowTest, on host backends) answers as the scan of the row in memory
// (intactBondBetween) for every particle and partner.
#include "kernels/ContactForces.hpp"

#include <gtest/gtest.h>

#include <random>

namespace icedem::contactkernel {

/// Counts, over every particle i and every index j, the answers of BondRowTest that differ from
/// intactBondBetween's; `yes` counts the pairs that share an intact bond.
struct RowTestMismatches {
  BondState bs;
  int n;
  KOKKOS_INLINE_FUNCTION void operator()(const int i, long long &wrong, long long &yes) const {
    const BondRowTest row(bs, i);
    for (int j = 0; j < n; ++j) {
      const bool scan = intactBondBetween(bs, i, j);
      wrong += row.intactBondTo(bs, i, j) != scan ? 1 : 0;
      yes += scan ? 1 : 0;
    }
  }
};

} // namespace icedem::contactkernel

using namespace icedem;
using namespace icedem::contactkernel;

TEST(ContactKernel, BondRowTestAnswersAsTheRowScan) {
  // Rows of every length up to the capacity, partners drawn with repeats (the first slot of a
  // partner decides), bonds broken at random. On a host backend rows of 6 and 8 slots are held in
  // registers and one of 11, longer than BondRowTest::kSlots, is scanned in memory.
  const int n = 240;
  for (int cap : {6, BondRowTest::kSlots, 11}) {
    BondState bs;
    bs.allocate(n, cap);
    auto partner = Kokkos::create_mirror_view(bs.partner);
    auto intact = Kokkos::create_mirror_view(bs.intact);
    std::mt19937 rng(7 + cap);
    for (int i = 0; i < n; ++i) {
      const int length = i % (cap + 1);
      for (int s = 0; s < cap; ++s) {
        partner(i, s) = s < length ? int(rng() % 24) : -1;
        intact(i, s) = s < length ? (unsigned char)(rng() % 3 != 0) : (unsigned char)(rng() % 2);
      }
    }
    Kokkos::deep_copy(bs.partner, partner);
    Kokkos::deep_copy(bs.intact, intact);
    long long wrong = 0, yes = 0;
    Kokkos::parallel_reduce("icedem::test_row_test", RangePolicy(0, n), RowTestMismatches{bs, n}, wrong, yes);
    EXPECT_EQ(wrong, 0) << "capacity " << cap;
    EXPECT_GT(yes, n) << "capacity " << cap; // the rows have intact bonds to test against
  }
}
