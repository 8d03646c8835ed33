// The same case twice gives a bit-identical state; with and without re-sorting, the same physics.
#include "CliRun.hpp"
#include "TestScenes.hpp"
#include "src/config/CaseConfig.hpp"
#include "src/geometry/Builders.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

using namespace icedem;

namespace {

Simulation defaultCase(int sortInterval) {
  const CaseConfig c = loadCase(test::sourceDir() + "/cases/plate_impact.toml",
                                {"plate.length=0.5", "plate.width=0.5", "sphere.0.position=[0.25, 0.25, 0.075]"});
  const Scene s = buildScene(c);
  SimParams p = buildParams(c, s);
  p.sortInterval = sortInterval;
  return Simulation(p, s);
}

template <class T> bool bitEqual(const std::vector<T> &a, const std::vector<T> &b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

} // namespace

TEST(Determinism, SameCaseTwiceIsBitIdentical) {
  Simulation a = defaultCase(20), b = defaultCase(20);
  a.advance(3000);
  b.advance(3000);
  ASSERT_GT(a.sorts(), 1);
  const HostParticles ha = a.hostParticles(), hb = b.hostParticles();
  EXPECT_TRUE(bitEqual(ha.x, hb.x));
  EXPECT_TRUE(bitEqual(ha.v, hb.v));
  EXPECT_TRUE(bitEqual(ha.w, hb.w));
  EXPECT_TRUE(bitEqual(ha.intactBonds, hb.intactBonds));
}

// Sorting changes only the order in which each particle sums its forces, so the two runs differ
// by round-off, which the impact amplifies only slowly over 3000 steps (~13 ms): positions agree
// to 1e-9 m (the particles are 32 mm) and the same bonds are intact.
TEST(Determinism, ResortingGivesSamePhysics) {
  Simulation sorted = defaultCase(20), unsorted = defaultCase(0);
  sorted.advance(3000);
  unsorted.advance(3000);
  EXPECT_GT(sorted.sorts(), 1);
  EXPECT_EQ(unsorted.sorts(), 0);
  const HostParticles hs = sorted.hostParticles(), hu = unsorted.hostParticles();
  double worst = 0.0;
  for (size_t i = 0; i < hs.x.size(); ++i)
    worst = std::max(worst, norm(hs.x[i] - hu.x[i]));
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(hs.intactBonds, hu.intactBonds);
  // The striker has hit the plate by then: the comparison covers contact physics too.
  const Vec3 strikerV = hs.v.back();
  EXPECT_GT(strikerV.z, -6.0 + 0.01);
}
