// Contact candidates against a brute-force O(N^2) search, before and after sort-by-cell, and the
// tangential history carried across a rebuild in the middle of a contact.
#include "TestScenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <utility>

#include "kernels/NeighborList.hpp"
#include "kernels/SortByCell.hpp"

#include <cfloat>

using namespace icedem;
using namespace icedem::test;

namespace {

Scene randomPacking(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(0.0, 0.25), rad(0.004, 0.01);
  Scene s;
  for (int i = 0; i < n; ++i)
    s.particles.push_back(sphere({pos(rng), pos(rng), 0.4 * pos(rng)}, {}, rad(rng), 920.0));
  return s;
}

std::set<std::pair<int, int>> bruteForce(const Scene &s, double skin) {
  std::set<std::pair<int, int>> out;
  const int n = int(s.particles.size());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (i == j)
        continue;
      const double cut = s.particles[i].radius + s.particles[j].radius + skin;
      const Vec3 d = s.particles[j].x - s.particles[i].x;
      if (dot(d, d) < cut * cut)
        out.insert({i, j});
    }
  return out;
}

std::set<std::pair<int, int>> fromSimulation(const Simulation &sim) {
  std::set<std::pair<int, int>> out;
  const auto rows = sim.hostContactCandidates();
  for (int i = 0; i < int(rows.size()); ++i)
    for (int j : rows[i])
      EXPECT_TRUE(out.insert({i, j}).second) << "duplicate candidate " << i << "-" << j;
  return out;
}

} // namespace

TEST(BruteForceNeighbors, RandomPackingsBeforeAndAfterSort) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Scene s = randomPacking(600, seed);
    SimParams p = basicParams(1e5, 0.9, 0.1);
    p.skin = 0.004;
    p.dt = 1e-6;
    p.contactCapacity = 4; // forces the count-overflow-reallocate path
    Simulation sim(p, s);
    const auto expected = bruteForce(s, p.skin);
    ASSERT_GT(expected.size(), 1000u);
    EXPECT_EQ(fromSimulation(sim), expected) << "unsorted, seed " << seed;
    sim.rebuildContacts(true);
    EXPECT_EQ(fromSimulation(sim), expected) << "after sort-by-cell, seed " << seed;
    EXPECT_EQ(sim.sorts(), 1);
  }
}

// Two spheres pressed together and sliding: the tangential spring builds up; a forced rebuild
// with sort in the middle of the contact must keep it exactly, so the forces continue bit for
// bit like those of a twin run without the rebuild.
TEST(BruteForceNeighbors, HistoryKeptAcrossRebuildMidContact) {
  const double r = 0.01, rho = 1000.0;
  SimParams p = basicParams(1e5, 0.5, 0.5);
  p.skin = 0.5 * r;
  p.dt = 2e-6;
  Scene s;
  // Overlapping by 0.1 mm: a fixed, b driven along y, so the tangential spring keeps loading.
  p.driveVelocity = {0, 1e-3, 0};
  s.particles.push_back(sphere({0.5, 0.5, 0.5}, {}, r, rho, kFixed));
  s.particles.push_back(sphere({0.5 + 2 * r - 1e-4, 0.5, 0.5}, {0, 1e-3, 0}, r, rho, kDriven));
  Simulation a(p, s), b(p, s);
  a.advance(200);
  b.advance(200);
  const Vec3 before = a.contactHistory(0, 1);
  ASSERT_GT(norm(before), 1e-9);
  a.rebuildContacts(true);
  const Vec3 after = a.contactHistory(0, 1);
  EXPECT_EQ(before.x, after.x);
  EXPECT_EQ(before.y, after.y);
  EXPECT_EQ(before.z, after.z);
  a.advance(200);
  b.advance(200);
  const HostParticles ha = a.hostParticles(), hb = b.hostParticles();
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(ha.x[i].x, hb.x[i].x);
    EXPECT_EQ(ha.x[i].y, hb.x[i].y);
    EXPECT_EQ(ha.f[i].x, hb.f[i].x);
    EXPECT_EQ(ha.f[i].y, hb.f[i].y);
  }
}

namespace {

/// A deep copy of a contact list (its own arrays, same sizes and values).
ContactState copyOf(const ContactState &c) {
  ContactState out;
  out.allocate(int(c.count.extent(0)), c.capacity, int(c.wallHistory.extent(1)));
  FieldTable<ContactState>::visit([&](auto field) {
    using Fd = decltype(field);
    Kokkos::deep_copy(Fd::of(out), Fd::of(c));
  });
  return out;
}

/// Distinct tangential histories in every used slot of `c` (the pairs' values are carried by
/// id; the unused slots stay empty, as every build leaves them).
void fillHistory(ContactState &c, unsigned seed) {
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), c.history);
  const auto count = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), c.count);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1e-4, 1e-4);
  for (size_t i = 0; i < h.extent(0); ++i)
    for (int s = 0; s < std::min(count(i), int(h.extent(1))); ++s)
      for (int d = 0; d < 3; ++d)
        h(i, s, d) = u(rng);
  Kokkos::deep_copy(c.history, h);
}

/// A host copy of a View of the contact list (in the device's layout).
template <class V>
using HostCopy = decltype(Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), std::declval<V>()));
struct HostRows {
  HostCopy<decltype(ContactState::count)> count;
  HostCopy<decltype(ContactState::partner)> partner, partnerId;
  HostCopy<decltype(ContactState::history)> history;
};
HostRows host(const ContactState &c) {
  HostRows r;
  r.count = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), c.count);
  r.partner = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), c.partner);
  r.partnerId = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), c.partnerId);
  r.history = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), c.history);
  return r;
}

} // namespace

// After the particles are put into the cell list's order, the list derived from the old one
// (cellListInItsOrder) is the list a new binning gives: the same keys, cells, order and ranges;
// and the bounds of one pass are the particles' smallest and largest coordinates.
TEST(CellList, TheListInItsOrderIsTheListOfANewBinning) {
  const Scene s = randomPacking(900, 11);
  ParticleState ps;
  const int n = int(s.particles.size());
  ps.allocate(n);
  auto x = Kokkos::create_mirror(ps.x); // a copy of its own: the sort below writes ps.x in place
  double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) {
      const double c = d == 0 ? s.particles[i].x.x : d == 1 ? s.particles[i].x.y : s.particles[i].x.z;
      x(i, d) = c;
      lo[d] = std::min(lo[d], c);
      hi[d] = std::max(hi[d], c);
    }
  Kokkos::deep_copy(ps.x, x);
  double blo[3], bhi[3];
  particleBounds(ps, blo, bhi);
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(blo[d], lo[d]) << d;
    EXPECT_EQ(bhi[d], hi[d]) << d;
  }
  ParticleState none;
  particleBounds(none, blo, bhi);
  EXPECT_EQ(blo[0], DBL_MAX);
  EXPECT_EQ(bhi[2], -DBL_MAX);

  BondState bs;
  bs.allocate(n, 1);
  ContactState cs;
  cs.allocate(n, 1, 1);
  CellGrid grid;
  grid.ox = lo[0];
  grid.oy = lo[1];
  grid.oz = lo[2];
  grid.nx = grid.ny = 12;
  grid.nz = 5;
  grid.invSize = 1.0 / 0.021;
  CellList derived;
  buildCellList(ps, grid, derived);
  SortScratch scratch;
  permuteParticles(ps, bs, cs, derived.order, kSortBySlotAbove, &scratch);
  cellListInItsOrder(derived, n);
  CellList binned;
  buildCellList(ps, grid, binned);
  auto same = [&](const auto &a, const auto &b, const char *what) {
    const auto ha = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), a);
    const auto hb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), b);
    ASSERT_EQ(ha.extent(0), hb.extent(0)) << what;
    int differ = 0;
    for (size_t k = 0; k < ha.extent(0); ++k)
      differ += ha(k) != hb(k) ? 1 : 0;
    EXPECT_EQ(differ, 0) << what;
  };
  same(derived.keys, binned.keys, "keys");
  same(derived.cell, binned.cell, "cell");
  same(derived.order, binned.order, "order");
  same(derived.cellStart, binned.cellStart, "cellStart");
  same(derived.cellEnd, binned.cellEnd, "cellEnd");
  // The binning did sort: the particles were not in cell order before.
  int moved = 0;
  auto x2 = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.x);
  for (int i = 0; i < n; ++i)
    moved += x2(i, 0) != x(i, 0) ? 1 : 0;
  EXPECT_GT(moved, n / 2);
}

// The rebuild in place (each row from its own old row) against the build beside the old list:
// the same rows, slot for slot, with the same history, unused slots empty; and a row that
// outgrows the capacity is put back as it was (partner indices aside), so that the longer rows
// can be built from the old list.
TEST(BruteForceNeighbors, InPlaceRebuildGivesTheListBuiltBesideTheOld) {
  const Scene s = randomPacking(600, 4);
  SimParams p = basicParams(1e5, 0.9, 0.1);
  p.dt = 1e-6;
  Simulation sim(p, s);
  const ParticleState &ps = sim.particles();
  const int n = ps.n;
  CellGrid grid;
  grid.nx = grid.ny = 10;
  grid.nz = 4;
  grid.invSize = 1.0 / 0.026; // 2 r_max + the larger skin
  CellList cl;
  buildCellList(ps, grid, cl);
  const double skinOld = 0.0005, skinNew = 0.006;

  // The old list, at a small skin: its longest row is the capacity of the second check.
  ContactState none;
  none.allocate(n, 1, 1);
  ContactState old32;
  old32.allocate(n, kInPlaceContactSlots, 1);
  const int longestOld = buildContactCandidates(ps, cl, skinOld, old32, none);
  fillHistory(old32, 7);
  ContactState fresh32;
  fresh32.allocate(n, kInPlaceContactSlots, -1);
  fresh32.wallHistory = old32.wallHistory;
  const int longestNew = buildContactCandidates(ps, cl, skinNew, fresh32, old32);
  ASSERT_LE(longestNew, kInPlaceContactSlots);
  ASSERT_LT(longestOld, longestNew);
  ASSERT_GE(longestOld, 2);

  // Rows long enough: the same list.
  {
    ContactState inPlace = copyOf(old32);
    EXPECT_EQ(rebuildContactCandidatesInPlace(ps, cl, skinNew, inPlace), longestNew);
    const HostRows a = host(fresh32), b = host(inPlace);
    int carried = 0;
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(a.count(i), b.count(i)) << i;
      for (int k = 0; k < kInPlaceContactSlots; ++k) {
        ASSERT_EQ(a.partner(i, k), b.partner(i, k)) << i << " slot " << k;
        ASSERT_EQ(a.partnerId(i, k), b.partnerId(i, k)) << i << " slot " << k;
        for (int d = 0; d < 3; ++d)
          ASSERT_EQ(a.history(i, k, d), b.history(i, k, d)) << i << " slot " << k;
        carried += k < a.count(i) && a.history(i, k, 0) != 0.0 ? 1 : 0;
      }
    }
    EXPECT_GT(carried, n / 2); // histories of the old pairs did come across
  }

  // Rows of the old list's longest: the rows that outgrow it come back as they were, the others
  // as the build beside the old gives them.
  {
    const int cap = longestOld;
    ContactState old;
    old.allocate(n, cap, 1);
    ASSERT_EQ(buildContactCandidates(ps, cl, skinOld, old, none), cap);
    fillHistory(old, 8);
    ContactState fresh;
    fresh.allocate(n, cap, -1);
    fresh.wallHistory = old.wallHistory;
    buildContactCandidates(ps, cl, skinNew, fresh, old);
    ContactState inPlace = copyOf(old);
    EXPECT_EQ(rebuildContactCandidatesInPlace(ps, cl, skinNew, inPlace), longestNew);
    const HostRows before = host(old), a = host(fresh), b = host(inPlace);
    int outgrown = 0;
    for (int i = 0; i < n; ++i) {
      const bool grew = a.count(i) > cap;
      outgrown += grew ? 1 : 0;
      const HostRows &expected = grew ? before : a;
      ASSERT_EQ(expected.count(i), b.count(i)) << i;
      for (int k = 0; k < cap; ++k) {
        if (!grew) {
          ASSERT_EQ(expected.partner(i, k), b.partner(i, k)) << i << " slot " << k;
        }
        ASSERT_EQ(expected.partnerId(i, k), b.partnerId(i, k)) << i << " slot " << k;
        for (int d = 0; d < 3; ++d)
          ASSERT_EQ(expected.history(i, k, d), b.history(i, k, d)) << i << " slot " << k;
      }
    }
    EXPECT_GT(outgrown, 0);
    EXPECT_LT(outgrown, n);
  }
}
