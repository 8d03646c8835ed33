// Parallel bonds: failure in tension, shear and bending at the strength, and a bonded
// cantilever against Euler-Bernoulli beam theory.
#include "TestScenes.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <random>

using namespace icedem;
using namespace icedem::test;

namespace {

struct PullResult {
  double stressAtFailure = 0.0; // largest F/A carried before the bond let go
  bool broke = false;
};

// Particle 0 is fixed, particle 1 driven at `velocity`; both kinematic, so the bond force is the
// law's. The force on the fixed particle is the bond force; its maximum over the run, over the
// bond area, is the strength reached. Each step raises the stress by < 0.1% of the strength.
PullResult pullBond(const Vec3 &velocity, double sigmaB, double tauB, bool shearComponent) {
  const double r = 0.01, rho = 920.0, kn = 2.6e7;
  SimParams p = basicParams(kn, 0.9, 0.1);
  p.bond.sigmaB = sigmaB;
  p.bond.tauB = tauB;
  p.bond.zeta = dampingRatioFromRestitution(0.9);
  p.driveVelocity = velocity;
  p.skin = 0.1 * r;
  const double A = M_PI * r * r;
  const double breakStretch = std::min(sigmaB, tauB) * A / (0.5 * kn);
  p.dt = 1e-3 * breakStretch / norm(velocity);
  Scene s;
  s.particles.push_back(sphere({0, 0, 0}, {}, r, rho, kFixed));
  s.particles.push_back(sphere({2 * r, 0, 0}, velocity, r, rho, kDriven));
  s.bonds.push_back({0, 1});
  Simulation sim(p, s);
  PullResult out;
  for (int k = 0; k < 20000 && !out.broke; ++k) {
    sim.step();
    const HostParticles h = sim.hostParticles();
    const double f = shearComponent ? std::hypot(h.f[0].y, h.f[0].z) : h.f[0].x;
    out.stressAtFailure = std::max(out.stressAtFailure, f / A);
    out.broke = sim.intactBonds() == 0;
  }
  return out;
}

} // namespace

TEST(BondBreak, TensionAtSigmaB) {
  const double sigmaB = 0.5e6;
  const PullResult r = pullBond({1e-3, 0, 0}, sigmaB, 10 * sigmaB, false);
  ASSERT_TRUE(r.broke);
  std::printf("tension: failure at %.6g Pa, sigma_b %.6g Pa\n", r.stressAtFailure, sigmaB);
  EXPECT_NEAR(r.stressAtFailure, sigmaB, 0.01 * sigmaB);
}

TEST(BondBreak, ShearAtTauB) {
  const double tauB = 0.25e6;
  const PullResult r = pullBond({0, 1e-3, 0}, 10 * tauB, tauB, true);
  ASSERT_TRUE(r.broke);
  std::printf("shear: failure at %.6g Pa, tau_b %.6g Pa\n", r.stressAtFailure, tauB);
  EXPECT_NEAR(r.stressAtFailure, tauB, 0.01 * tauB);
}

// Pure bending: the two particles spin in opposite senses about z at rate w, so the bond points
// do not slide (no shear) and the bond bends by 2 w dt per step. It fails when
// sigma = |M_s| R / I reaches sigma_b, i.e. it carries M = sigma_b I / R.
TEST(BondBreak, BendingCarriesSigmaIOverR) {
  BondLaw law;
  law.modulus = 10e6;
  law.ksRatio = 0.5;
  law.lambda = 1.0;
  law.sigmaB = 1.5e6;
  law.tauB = 1.5e6;
  law.zeta = 0.0;
  const double r = 0.01;
  const BondSection sec = bondSection(law, r, r);
  const double mFail = law.sigmaB * sec.I / sec.R;
  BondPair p{};
  p.ra = p.rb = r;
  p.ma = p.mb = 0.004;
  p.Ia = p.Ib = 0.4 * 0.004 * r * r;
  p.xb = {2 * r, 0, 0};
  p.wa = {0, 0, -1.0};
  p.wb = {0, 0, 1.0};
  const double dt = 1e-4 * mFail / (sec.knBar * sec.I * 2.0);
  BondIncrement st{};
  double lastMoment = 0.0;
  bool broke = false;
  for (int k = 0; k < 100000 && !broke; ++k) {
    const BondForce f = evaluateBond(law, p, 2 * r, st, dt);
    EXPECT_LT(norm(f.state.shear), 1e-12);
    if (f.broken) {
      broke = true;
      lastMoment = norm(f.state.bending);
    }
    st = f.state;
  }
  ASSERT_TRUE(broke);
  std::printf("bending: failure at M = %.6g N m, sigma_b I / R = %.6g N m\n", lastMoment, mFail);
  EXPECT_NEAR(lastMoment, mFail, 0.01 * mFail);
}

// A chain of N + 1 spheres of diameter D = 2 r along x, bonded neighbour to neighbour, particle 0
// fixed (clamped: it neither moves nor turns), loaded by gravity g on every free particle.
//
// Effective modulus of the chain: a bond of length L0 = 2 r bent by a relative rotation dtheta
// carries M = kn_bar I_b dtheta, with kn_bar = E / (2 r); the curvature is kappa = dtheta / L0, so
// the chain's bending stiffness is EI = kn_bar I_b L0 = E I_b with I_b = pi R^4 / 4 (R = r):
// the chain is an Euler-Bernoulli beam of modulus E and second moment I_b.
// Tip deflection of a cantilever under point loads P_k = m g at x_k = k L0 (superposition):
//   delta = sum_k P_k x_k^2 (3 L - x_k) / (6 E I_b),  L = N L0.
// Neglected: the chain's discreteness (moment sampled at bond midpoints, O(1/N^2) = 0.25%) and
// shear compliance (sum of V / (ks_bar A) over bonds, about 1.5 R^2 / L^2 of it: < 1%), so the
// measured deflection must lie within 5% of the formula.
TEST(Cantilever, TipDeflectionMatchesEulerBernoulli) {
  const int N = 10;
  const double r = 0.01, rho = 920.0, E = 10e6, g = 1.0;
  SimParams p = basicParams(0.0, 0.9, 0.1);
  for (ContactLaw *law : {&p.particleContact, &p.wallContact})
    law->modulus = E;
  p.bond.modulus = E;
  p.bond.zeta = 0.7; // heavy damping: only the static answer is asked for
  p.gravity = {0, 0, -g};
  p.skin = 0.1 * r;
  Scene s;
  for (int k = 0; k <= N; ++k)
    s.particles.push_back(sphere({2 * r * k, 0, 0}, {}, r, rho, k == 0 ? kFixed : kFree));
  for (int k = 0; k < N; ++k)
    s.bonds.push_back({k, k + 1});
  const TimeStepBound b = stableTimeStep(p, s);
  p.dt = 0.5 * b.bound;
  Simulation sim(p, s);
  const double L0 = 2 * r, L = N * L0, m = sphereMass(r, rho);
  const double EI = E * M_PI * r * r * r * r / 4.0;
  double expected = 0.0;
  for (int k = 1; k <= N; ++k) {
    const double xk = k * L0;
    expected += m * g * xk * xk * (3 * L - xk) / (6 * EI);
  }
  // The per-bond damping (stiffness-proportional) barely damps the beam's first mode, so the
  // static deflection is taken as the time average of the tip over 40 periods of that mode
  // (omega_1 = 3.516 sqrt(EI / (m_line L^4)), m_line = m / L0) after 4 periods of transient: the
  // average of the remaining oscillation (amplitude < 100% of the deflection) over 40 periods is
  // within amplitude / (40 pi) < 1% of it.
  const double omega1 = 3.516 * std::sqrt(EI / (m / L0 * L * L * L * L));
  const long long period = (long long)(2 * M_PI / omega1 / p.dt);
  sim.advance(4 * period);
  const int samples = 40 * 40;
  double tip = 0.0;
  for (int k = 0; k < samples; ++k) {
    sim.advance(period / 40);
    tip += -sim.hostParticles().x[N].z / samples;
  }
  std::printf("cantilever: tip deflection %.6g m, Euler-Bernoulli %.6g m (%+.2f%%), %lld steps\n", tip, expected,
              100.0 * (tip / expected - 1.0), sim.steps());
  EXPECT_NEAR(tip, expected, 0.05 * expected);
  EXPECT_EQ(sim.intactBonds(), N);
}

namespace {
bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool sameBits(const Vec3 &a, const Vec3 &b) { return sameBits(a.x, b.x) && sameBits(a.y, b.y) && sameBits(a.z, b.z); }
} // namespace

// The constants of a bond between two like particles, worked out once for the law, give what the
// bond's own evaluation gives, bit for bit, with damping on; a pair of other particles takes its
// own. Random kinematics, incremental state and rest lengths over many draws.
TEST(BondConstants, CommonParticleGivesTheBondsOwnBits) {
  BondLaw plain;
  plain.modulus = 1.0345e9;
  plain.ksRatio = 0.5;
  plain.lambda = 1.0;
  plain.sigmaB = 0.6e6;
  plain.tauB = 0.8e6;
  plain.zeta = 0.0335;
  const double r = 0.016, rho = 920.0;
  SceneParticle like;
  like.radius = r;
  like.density = rho;
  const BondLaw common = withCommonParticle(plain, r, like.mass(), like.inertia());
  ASSERT_TRUE(common.hasCommon);
  SceneParticle other = like;
  other.radius = 0.7 * r;
  std::mt19937_64 rng(20261221);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&](double scale) { return Vec3{scale * u(rng), scale * u(rng), scale * u(rng)}; };
  for (int k = 0; k < 2000; ++k) {
    const bool alike = k % 2 == 0;
    const SceneParticle &b = alike ? like : other;
    BondPair p;
    p.xa = vec(0.5);
    p.xb = p.xa + Vec3{r + b.radius, 0.0, 0.0} + vec(1e-4);
    p.va = vec(0.4);
    p.vb = vec(0.4);
    p.wa = vec(3.0);
    p.wb = vec(3.0);
    p.ra = like.radius;
    p.rb = b.radius;
    p.ma = like.mass();
    p.mb = b.mass();
    p.Ia = like.inertia();
    p.Ib = b.inertia();
    BondIncrement old;
    old.shear = vec(20.0);
    old.bending = vec(0.2);
    old.twist = 0.1 * u(rng);
    const double L0 = r + b.radius + 1e-5 * u(rng), dt = 6e-6;
    const BondForce x = evaluateBond(plain, p, L0, old, dt), y = evaluateBond(common, p, L0, old, dt);
    ASSERT_TRUE(sameBits(x.forceOnA, y.forceOnA) && sameBits(x.torqueOnA, y.torqueOnA) &&
                sameBits(x.torqueOnB, y.torqueOnB) && sameBits(x.state.shear, y.state.shear) &&
                sameBits(x.state.bending, y.state.bending) && sameBits(x.state.twist, y.state.twist) &&
                sameBits(x.sigma, y.sigma) && sameBits(x.tau, y.tau) && x.broken == y.broken)
        << "draw " << k << (alike ? " (like particles)" : " (unlike particles)");
  }
  // The law's constants are those of a bond between two like particles.
  const BondConstants c = bondConstants(plain, r, r, like.mass(), like.mass(), like.inertia(), like.inertia());
  EXPECT_TRUE(sameBits(c.kN, common.common.kN) && sameBits(c.cT, common.common.cT) &&
              sameBits(c.rOverI, common.common.rOverI));
}
