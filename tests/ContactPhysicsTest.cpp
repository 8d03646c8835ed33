// Contact physics against analytic answers: restitution of a normal impact and Coulomb sliding.
#include "TestScenes.hpp"
#include "src/io/Checkpoint.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace icedem;
using namespace icedem::test;

namespace {

// Two equal spheres approach head-on at relative speed 2 v0; the measured restitution is the
// ratio of relative speeds after and before. dt = contact duration / 200 so that the integrator
// error (first order in the damping term) stays far below the 1% tolerance.
double twoSphereRestitution(double e) {
  const double r = 0.01, rho = 1000.0, kn = 1e5, v0 = 0.5;
  SimParams p = basicParams(kn, e, 0.3);
  const double meff = 0.5 * sphereMass(r, rho);
  const double tc = M_PI * std::sqrt(meff / kn);
  p.dt = tc / 200.0;
  p.skin = 0.2 * r;
  Scene s;
  s.particles.push_back(sphere({-r - 1e-4, 0, 0}, {v0, 0, 0}, r, rho));
  s.particles.push_back(sphere({r + 1e-4, 0, 0}, {-v0, 0, 0}, r, rho));
  Simulation sim(p, s);
  const long long steps = (long long)(3.0 * tc / p.dt) + 400;
  sim.advance(steps);
  const HostParticles h = sim.hostParticles();
  EXPECT_GT(h.x[1].x - h.x[0].x, 2 * r); // separated again
  return (h.v[1].x - h.v[0].x) / (2 * v0);
}

double wallRestitution(double e) {
  const double r = 0.01, rho = 1000.0, kn = 1e5, v0 = 0.5;
  SimParams p = basicParams(kn, e, 0.3);
  const double m = sphereMass(r, rho);
  const double tc = M_PI * std::sqrt(m / kn);
  p.dt = tc / 200.0;
  p.skin = 0.2 * r;
  Scene s;
  s.particles.push_back(sphere({0, 0, r + 1e-4}, {0, 0, -v0}, r, rho));
  addFloor(s);
  Simulation sim(p, s);
  sim.advance((long long)(3.0 * tc / p.dt) + 400);
  const HostParticles h = sim.hostParticles();
  EXPECT_GT(h.x[0].z, r);
  return h.v[0].z / v0;
}

} // namespace

TEST(Restitution, TwoSpheresNormalImpact) {
  for (double e : {0.3, 0.9}) {
    const double measured = twoSphereRestitution(e);
    std::printf("two spheres: e = %.2f, measured %.5f\n", e, measured);
    EXPECT_NEAR(measured, e, 0.01 * e) << "e = " << e;
  }
}

TEST(Restitution, SphereOnWall) {
  for (double e : {0.3, 0.9}) {
    const double measured = wallRestitution(e);
    std::printf("sphere on wall: e = %.2f, measured %.5f\n", e, measured);
    EXPECT_NEAR(measured, e, 0.01 * e) << "e = " << e;
  }
}

// A sphere resting on a plane (at its static overlap m g / K_n) is launched at v0 without spin.
// While it slips, friction mu m g decelerates it at mu g; it rolls once v = omega r, at
// t = 2 v0 / (7 mu g). The deceleration is measured over the middle of the slipping phase.
TEST(SlidingFriction, DeceleratesAtMuG) {
  const double r = 0.05, rho = 2000.0, kn = 1e6, mu = 0.3, g = 9.81, v0 = 1.0;
  SimParams p = basicParams(kn, 0.5, mu);
  p.gravity = {0, 0, -g};
  const double m = sphereMass(r, rho);
  p.dt = 0.02 * std::sqrt(m / kn);
  p.skin = 0.1 * r;
  Scene s;
  s.particles.push_back(sphere({0, 0, r - m * g / kn}, {v0, 0, 0}, r, rho));
  addFloor(s);
  Simulation sim(p, s);
  const double tRoll = 2.0 * v0 / (7.0 * mu * g);
  const long long n1 = (long long)(0.2 * tRoll / p.dt), n2 = (long long)(0.8 * tRoll / p.dt);
  sim.advance(n1);
  const double t1 = sim.time(), v1 = sim.hostParticles().v[0].x;
  sim.advance(n2 - n1);
  const double t2 = sim.time(), v2 = sim.hostParticles().v[0].x;
  const double decel = (v1 - v2) / (t2 - t1);
  std::printf("sliding: deceleration %.5f m/s^2, mu g %.5f m/s^2\n", decel, mu * g);
  EXPECT_NEAR(decel, mu * g, 0.02 * mu * g);
  // Friction on the floor: -mu m g along x (the floor is pulled forward).
  EXPECT_NEAR(sim.wallForces()[0], mu * m * g, 0.02 * mu * m * g);
  // After the slip phase it rolls at 5/7 v0.
  sim.advance((long long)(1.0 * tRoll / p.dt));
  const HostParticles h = sim.hostParticles();
  EXPECT_NEAR(h.v[0].x, 5.0 / 7.0 * v0, 0.02 * v0);
  EXPECT_NEAR(h.w[0].y * r, h.v[0].x, 0.02 * v0);
}

namespace {

// Hertz-Mindlin through the engine's kernels: a head-on impact of two spheres of radius r (or of
// one on a rigid plane wall) at speed v0 each; returns the restitution and the time the pair
// overlapped. E = 1 GPa, nu = 0.3, so that t_c of Hertz is known in closed form.
std::pair<double, double> hertzImpact(double e, bool wall) {
  const double r = 0.016, rho = 920.0, v0 = 0.2, E = 1e9, nu = 0.3;
  SimParams p = basicParams(0.0, e, 0.3);
  p.contactModel = ContactModel::Hertz;
  for (ContactLaw *law : {&p.particleContact, &p.wallContact}) {
    law->modulus = E;
    law->poisson = nu;
  }
  p.wallContact.rigidWall = true;
  p.bond.kn = 1e6;
  const double m = sphereMass(r, rho), meff = wall ? m : 0.5 * m;
  const double estar = (wall ? 1.0 : 0.5) * E / (1 - nu * nu), rstar = wall ? r : 0.5 * r;
  const double kh = 4.0 / 3.0 * estar * std::sqrt(rstar), v = wall ? v0 : 2 * v0;
  const double tc = 2.9432 * std::pow(5.0 * meff * v * v / (4.0 * kh), 0.4) / v;
  p.dt = tc / 400.0;
  p.skin = 0.2 * r;
  Scene s;
  if (wall) {
    s.particles.push_back(sphere({0, 0, r + 1e-6}, {0, 0, -v0}, r, rho));
    addFloor(s);
  } else {
    s.particles.push_back(sphere({-r - 1e-6, 0, 0}, {v0, 0, 0}, r, rho));
    s.particles.push_back(sphere({r + 1e-6, 0, 0}, {-v0, 0, 0}, r, rho));
  }
  Simulation sim(p, s);
  long long touching = 0;
  for (int k = 0; k < 1600; ++k) {
    sim.advance(1);
    const HostParticles h = sim.hostParticles();
    const double gap = wall ? h.x[0].z - r : h.x[1].x - h.x[0].x - 2 * r;
    touching += gap < 0.0;
  }
  const HostParticles h = sim.hostParticles();
  const double rest = wall ? h.v[0].z / v0 : (h.v[1].x - h.v[0].x) / (2 * v0);
  return {rest, touching * p.dt / tc};
}

} // namespace

// A glancing impact builds a tangential history in both spheres' candidate slots; once the pair
// has parted, every slot holds exactly +0.0 (the kernel leaves out the store where the slot holds
// those bits already, and must still write the zero when the pair parts).
TEST(ContactHistory, APartedPairHoldsPositiveZero) {
  const double r = 0.01, rho = 1000.0, kn = 1e5, v0 = 0.5;
  SimParams p = basicParams(kn, 0.5, 0.3);
  const double meff = 0.5 * sphereMass(r, rho);
  const double tc = M_PI * std::sqrt(meff / kn);
  p.dt = tc / 200.0;
  p.skin = 0.2 * r;
  Scene s;
  // Centres 0.5 r apart across the approach: they meet once their gap along x is sqrt(3.75) r.
  s.particles.push_back(sphere({-r - 1e-4, 0.25 * r, 0}, {v0, 0, 0}, r, rho));
  s.particles.push_back(sphere({r + 1e-4, -0.25 * r, 0}, {-v0, 0, 0}, r, rho));
  const double meet = (2 * r + 2e-4 - std::sqrt(3.75) * r) / (2 * v0);
  Simulation sim(p, s);
  auto history = [&] {
    CheckpointData cp;
    sim.saveState(cp, "engine");
    return cp.d("engine/contact_history");
  };
  // Into the contact: the spheres overlap and the tangential spring is loaded.
  sim.advance((long long)((meet + 0.4 * tc) / p.dt));
  const HostParticles mid = sim.hostParticles();
  ASSERT_LT(norm(mid.x[1] - mid.x[0]), 2 * r);
  double loaded = 0.0;
  for (double h : history())
    loaded = std::max(loaded, std::abs(h));
  EXPECT_GT(loaded, 1e-7);
  // Apart again, then on for as long: the slots were zeroed when the pair parted.
  sim.advance((long long)(3.0 * tc / p.dt) + 400);
  const HostParticles end = sim.hostParticles();
  ASSERT_GT(norm(end.x[1] - end.x[0]), 2 * r);
  for (double h : history())
    EXPECT_EQ(doubleBits(h), 0);
}

TEST(Restitution, HertzMindlinThroughTheKernels) {
  // Elastic: the overlap lasts Hertz's t_c (within 2 steps of 400) and no energy is lost.
  for (bool wall : {false, true}) {
    auto [rest, tRatio] = hertzImpact(1.0, wall);
    std::printf("hertz %s: e = 1, measured %.5f, contact time / t_c %.4f\n", wall ? "on wall" : "pair", rest, tRatio);
    EXPECT_NEAR(rest, 1.0, 1e-3);
    EXPECT_NEAR(tRatio, 1.0, 5e-3);
    for (double e : {0.3, 0.9}) {
      auto [re, te] = hertzImpact(e, wall);
      std::printf("hertz %s: e = %.2f, measured %.5f\n", wall ? "on wall" : "pair", e, re);
      EXPECT_NEAR(re, e, 0.01 * e) << "e = " << e;
    }
  }
}
