// Contact candidates against a brute-force O(N^2) search, before and after sort-by-cell, and the
// tangential history carried across a rebuild in the middle of a contact.
#include "TestScenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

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
