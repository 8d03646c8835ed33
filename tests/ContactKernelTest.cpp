// The contact loop's shortcuts against the plain loop they replace, on the build's backend: the
// bond row held in registers (BondRowTest) answers as the scan of the row in memory
// (intactBondBetween), and both forms of ParticleForces' loop, with the screening pass (a first
// pass that marks the slots with work; a GPU backend's) and without it (a host backend's), give
// the bits of evaluating every candidate slot, for pairs within round-off of touching.
#include "kernels/ContactForces.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <type_traits>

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

/// The plain loop: every candidate slot without an intact bond evaluated in slot order (what
/// ParticleForces gives without its screening pass), its forces into f and t.
template <class Law> struct EverySlot {
  ParticleState ps;
  BondState bs;
  ContactState cs;
  ContactLaw law;
  double dt;
  Vec3View f, t;
  KOKKOS_INLINE_FUNCTION void operator()(const int i) const {
    Vec3 fi, ti;
    const int count = cs.count(i) < cs.capacity ? cs.count(i) : cs.capacity;
    for (int s = 0; s < count; ++s) {
      const int j = cs.partner(i, s);
      if (intactBondBetween(bs, i, j))
        continue;
      Vec3 fc, tc;
      if (slotContact<Law>(ps, cs, law, dt, i, s, j, fc, tc)) {
        fi += fc;
        ti += tc;
      }
    }
    store3(f, i, fi);
    store3(t, i, ti);
  }
};

} // namespace icedem::contactkernel

using namespace icedem;
using namespace icedem::contactkernel;

TEST(ContactKernel, BondRowTestAnswersAsTheRowScan) {
  // Rows of every length up to the capacity, partners drawn with repeats (the first slot of a
  // partner decides), bonds broken at random; capacities of 6 and 8 are held in registers, one of
  // 11 is longer than BondRowTest::kSlots and scanned in memory.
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

TEST(ContactKernel, ScreenedSlotsGiveEveryPairsBits) {
  // Pairs of spheres whose gap lies within 1e-17 to 1e-9 of a radius of touching, either way,
  // or is zero; radii differ by up to 1e-3. Each particle's candidates: its pair partner and five
  // far particles (up to six slots with work: more than one round of the marked slots). Histories: zero, -0.0 (not
  // +0.0, so it is stored), or loaded (a pair apart with a history to zero). The contact loop, with its screening pass
  // and without, and the plain loop start from copies of the same histories and must agree bit for bit in forces,
  // torques and histories.
  const int pairs = 4000, n = 2 * pairs;
  const double r = 0.05, dt = 2e-6;
  ParticleState ps;
  ps.allocate(n);
  BondState bs;
  bs.allocate(n, 1);
  ContactState cs;
  cs.allocate(n, 8, 1);
  auto x = Kokkos::create_mirror(ps.x);       // copies of their own, also on a host backend
  auto flipped = Kokkos::create_mirror(ps.x); // pairs apart touch, touching pairs part by 0.01 r
  auto v = Kokkos::create_mirror_view(ps.v);
  auto w = Kokkos::create_mirror_view(ps.w);
  auto radius = Kokkos::create_mirror_view(ps.radius);
  auto mass = Kokkos::create_mirror_view(ps.mass);
  auto inertia = Kokkos::create_mirror_view(ps.inertia);
  auto id = Kokkos::create_mirror_view(ps.id);
  auto count = Kokkos::create_mirror_view(cs.count);
  auto partner = Kokkos::create_mirror_view(cs.partner);
  auto partnerId = Kokkos::create_mirror_view(cs.partnerId);
  auto history = Kokkos::create_mirror_view(cs.history);
  std::mt19937_64 rng(2015);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), exponent(-17.0, -9.0);
  for (int k = 0; k < pairs; ++k) {
    const int a = 2 * k, b = a + 1;
    const double ra = r * (1.0 + 1e-3 * unit(rng)), rb = r * (1.0 + 1e-3 * unit(rng));
    Vec3 u{unit(rng), unit(rng), unit(rng)};
    u = (1.0 / norm(u)) * u;
    const double gap = k % 16 == 0 ? 0.0 : (unit(rng) < 0 ? -1.0 : 1.0) * r * std::pow(10.0, exponent(rng));
    const Vec3 ca{10.0 * r * (k % 64), 10.0 * r * (k / 64), 0.0};
    const Vec3 cb = ca + (ra + rb + gap) * u, cf = ca + (ra + rb + (gap > 0.0 ? -gap : 0.01 * r)) * u;
    const double pa[3] = {ca.x, ca.y, ca.z}, pb[3] = {cb.x, cb.y, cb.z}, pf[3] = {cf.x, cf.y, cf.z};
    for (int c = 0; c < 3; ++c) {
      x(a, c) = pa[c];
      x(b, c) = pb[c];
      flipped(a, c) = pa[c];
      flipped(b, c) = pf[c];
      v(a, c) = 0.1 * unit(rng);
      v(b, c) = 0.1 * unit(rng);
      w(a, c) = unit(rng);
      w(b, c) = unit(rng);
    }
    radius(a) = ra;
    radius(b) = rb;
  }
  for (int i = 0; i < n; ++i) {
    mass(i) = 900.0 * 4.0 / 3.0 * M_PI * std::pow(radius(i), 3);
    inertia(i) = 0.4 * mass(i) * radius(i) * radius(i);
    id(i) = (7919 * i) % n; // a permutation: the canonical order is not the index order
  }
  for (int i = 0; i < n; ++i) {
    count(i) = 6;
    const int mate = i ^ 1, far1 = (i + 2 * 97) % n, far2 = (i + 2 * 1013 + 1) % n;
    const int far3 = (i + 2 * 331) % n, far4 = (i + 2 * 577 + 1) % n, far5 = (i + 2 * 1409) % n;
    const int slots[6] = {mate, far1, far2, far3, far4, far5};
    for (int s = 0; s < 6; ++s) {
      partner(i, s) = slots[s];
      partnerId(i, s) = id(slots[s]);
      const int kind = int(rng() % 4);
      for (int c = 0; c < 3; ++c)
        history(i, s, c) = kind == 0 ? 0.0 : kind == 1 ? -0.0 : 1e-7 * unit(rng);
    }
  }
  Kokkos::deep_copy(ps.x, x);
  Kokkos::deep_copy(ps.v, v);
  Kokkos::deep_copy(ps.w, w);
  Kokkos::deep_copy(ps.radius, radius);
  Kokkos::deep_copy(ps.mass, mass);
  Kokkos::deep_copy(ps.inertia, inertia);
  Kokkos::deep_copy(ps.id, id);
  Kokkos::deep_copy(cs.count, count);
  Kokkos::deep_copy(cs.partner, partner);
  Kokkos::deep_copy(cs.partnerId, partnerId);
  Kokkos::deep_copy(cs.history, history);

  ContactLaw law;
  law.modulus = 1e9;
  law.zeta = 0.2;
  law.mu = 0.4;
  // Each form of the loop from copies of the same histories, against the plain loop, for two
  // steps: in the second the pairs apart touch and the touching pairs part by 0.01 r, beyond the
  // screening pass's margin, so that the histories they stored must be zeroed.
  auto compare = [&](auto tag, auto screenedTag) {
    using Law = decltype(tag);
    constexpr bool kScreened = decltype(screenedTag)::value;
    ContactState plain = cs;
    using HistoryView = decltype(cs.history);
    plain.history = HistoryView("icedem::test_history", n, cs.capacity);
    Kokkos::deep_copy(plain.history, cs.history);
    ContactState loop = plain;
    loop.history = HistoryView("icedem::test_history", n, cs.capacity);
    Kokkos::deep_copy(loop.history, cs.history);
    Vec3View f("icedem::test_f", n), t("icedem::test_t", n);
    for (int step = 0; step < 2; ++step) {
      Kokkos::deep_copy(ps.x, step == 0 ? x : flipped);
      Kokkos::parallel_for("icedem::test_every_slot", RangePolicy(0, n), EverySlot<Law>{ps, bs, plain, law, dt, f, t});
      Kokkos::parallel_for("icedem::test_contacts", RangePolicy(0, n),
                           ParticleForces<Law, false, kScreened>{ps, bs, loop, BondLaw{}, law, dt,
                                                                 ListedWallForces<Law>{}, RebuildGuard{}, BondTurn::Own,
                                                                 FoldedMotion{}});
      Kokkos::fence();
      auto hf = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), f);
      auto ht = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), t);
      auto sf = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.f);
      auto st = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.t);
      auto hh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), plain.history);
      auto sh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), loop.history);
      long long differ = 0, touching = 0, apart = 0;
      for (int i = 0; i < n; ++i) {
        bool any = false;
        for (int c = 0; c < 3; ++c) {
          differ += doubleBits(hf(i, c)) != doubleBits(sf(i, c)) || doubleBits(ht(i, c)) != doubleBits(st(i, c));
          any = any || hf(i, c) != 0.0;
          for (int s = 0; s < 6; ++s)
            differ += doubleBits(hh(i, s, c)) != doubleBits(sh(i, s, c));
        }
        (any ? touching : apart) += 1;
      }
      EXPECT_EQ(differ, 0) << (kScreened ? "screened" : "not screened") << ", step " << step;
      // Both kinds of pair are there: about half the gaps are overlaps.
      EXPECT_GT(touching, n / 4);
      EXPECT_GT(apart, n / 4);
    }
  };
  compare(HertzMindlin{}, std::true_type{});
  compare(HertzMindlin{}, std::false_type{});
  compare(LinearSpringDashpot{}, std::true_type{});
  compare(LinearSpringDashpot{}, std::false_type{});
}
