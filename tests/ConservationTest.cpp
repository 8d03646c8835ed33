// A free bonded cluster: momentum conserved to round-off and energy within 1% over 1e4 steps
// with every damping off.
#include "TestScenes.hpp"
#include "src/config/CaseConfig.hpp"
#include "src/geometry/Builders.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include <random>

using namespace icedem;
using namespace icedem::test;

namespace {

// A 5 x 4 x 3 simple-cubic block of 10 mm spheres, bonded to face neighbours, with random
// velocities and spins of a few cm/s (bond stresses stay far below any strength).
Simulation freeCluster(SimParams &p) {
  Scene s;
  const double D = 0.02;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i)
        s.particles.push_back(
            sphere({i * D, j * D, k * D}, {0.02 * u(rng), 0.02 * u(rng), 0.02 * u(rng)}, 0.5 * D, 920.0));
  for (auto &q : s.particles)
    q.w = {2 * u(rng), 2 * u(rng), 2 * u(rng)};
  bondNeighbours(s, 0, D * (1 + 1e-6));
  p = basicParams(2.6e5, 1.0, 0.1);
  p.skin = 0.2 * D;
  p.sortInterval = 50;
  // The default time step of every case: dt_safety x the stable bound.
  p.dt = RunConfig{}.dtSafety * stableTimeStep(p, s).bound;
  return Simulation(p, s);
}

} // namespace

TEST(MomentumConservation, FreeBondedCluster) {
  SimParams p;
  Simulation sim = freeCluster(p);
  const Diagnostics d0 = sim.diagnostics();
  double scale = 0.0; // sum of m |v|: the size of the momenta being summed
  for (const auto &v : sim.hostParticles().v)
    scale += norm(v);
  scale *= sphereMass(0.01, 920.0);
  sim.advance(10000);
  const Diagnostics d1 = sim.diagnostics();
  EXPECT_EQ(sim.intactBonds(), sim.bondCountInitial());
  EXPECT_NEAR(d1.momentum.x, d0.momentum.x, 1e-12 * scale);
  EXPECT_NEAR(d1.momentum.y, d0.momentum.y, 1e-12 * scale);
  EXPECT_NEAR(d1.momentum.z, d0.momentum.z, 1e-12 * scale);
  // Angular momentum about the origin: torques of each pair cancel exactly by construction.
  const double lScale = scale * 0.1 + 1e-6;
  EXPECT_NEAR(d1.angularMomentum.x, d0.angularMomentum.x, 1e-10 * lScale);
  EXPECT_NEAR(d1.angularMomentum.y, d0.angularMomentum.y, 1e-10 * lScale);
  EXPECT_NEAR(d1.angularMomentum.z, d0.angularMomentum.z, 1e-10 * lScale);
}

TEST(EnergyConservation, FreeBondedClusterUndamped) {
  SimParams p;
  Simulation sim = freeCluster(p);
  const Diagnostics d0 = sim.diagnostics();
  const double e0 = d0.kineticTranslation + d0.kineticRotation + sim.potentialEnergy();
  double worst = 0.0;
  for (int block = 0; block < 20; ++block) {
    sim.advance(500);
    const Diagnostics d = sim.diagnostics();
    const double e = d.kineticTranslation + d.kineticRotation + sim.potentialEnergy();
    worst = std::max(worst, std::fabs(e - e0) / e0);
  }
  EXPECT_EQ(sim.steps(), 10000);
  std::printf("energy: largest relative deviation %.4f over 1e4 steps\n", worst);
  EXPECT_LT(worst, 0.01) << "largest relative energy drift over 1e4 steps";
  // The energy really moved between kinetic and elastic forms (the test is not trivially idle).
  EXPECT_GT(sim.potentialEnergy(), 0.05 * e0);
}
