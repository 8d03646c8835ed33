// Force laws against hand computation (models are pure functions, evaluated on the host).
#include "kernels/models/ContactLaw.hpp"
#include "kernels/models/ParallelBond.hpp"
#include "kernels/models/WallGeometry.hpp"
#include "src/physics/IceMaterial.hpp"

#include <gtest/gtest.h>
#include <cmath>

using namespace icedem;

TEST(ForceLaw, DampingRatioFromRestitution) {
  // zeta = -ln e / sqrt(pi^2 + ln^2 e): e = 0.9 -> 0.033518, e = 0.3 -> 0.357857, e = 1 -> 0.
  EXPECT_NEAR(dampingRatioFromRestitution(0.9), 0.0335184, 1e-6);
  EXPECT_NEAR(dampingRatioFromRestitution(0.3), 0.3578571, 1e-6);
  EXPECT_EQ(dampingRatioFromRestitution(1.0), 0.0);
}

TEST(ForceLaw, ContactNormalSpringAndDashpot) {
  ContactLaw law;
  law.kn = 1e6;
  law.ksRatio = 0.5;
  law.zeta = 0.1;
  law.mu = 0.3;
  const double meff = 2.0, overlap = 1e-4, vn = -0.5; // approaching at 0.5 m/s
  const Vec3 n{1, 0, 0};
  const ContactForce c = evaluateContact(law, law.kn, meff, n, overlap, vn * n, Vec3{}, 1e-5, 0.05, 0.05);
  // F_n = K_n x_n - C_n dx_n with C_n = 2 zeta sqrt(m K_n) = 2*0.1*sqrt(2e6) = 282.8427 N s/m
  const double cn = 2 * 0.1 * std::sqrt(2e6);
  const double fn = 1e6 * 1e-4 - cn * vn; // 100 + 141.42 N, pushing a away from b (-x)
  EXPECT_NEAR(c.forceOnA.x, -fn, 1e-9);
  EXPECT_NEAR(c.forceOnA.y, 0.0, 1e-12);
  EXPECT_NEAR(norm(c.history), 0.0, 1e-15);
}

TEST(ForceLaw, ContactTangentialSpringAndCoulombCap) {
  ContactLaw law;
  law.kn = 1e6;
  law.ksRatio = 0.5;
  law.zeta = 0.0;
  law.mu = 0.3;
  const Vec3 n{0, 0, 1};
  const double dt = 1e-5;
  // Stick: b slides +x at 1 mm/s relative to a, history 1e-6 m: xs = 1e-6 + 1e-8, F_s = K_s xs on a.
  ContactForce c = evaluateContact(law, law.kn, 1.0, n, 1e-4, Vec3{1e-3, 0, 0}, Vec3{1e-6, 0, 0}, dt, 0.05, 0.05);
  EXPECT_NEAR(c.forceOnA.x, 0.5e6 * (1e-6 + 1e-8), 1e-12);
  EXPECT_NEAR(c.forceOnA.z, -100.0, 1e-9);
  EXPECT_NEAR(c.history.x, 1e-6 + 1e-8, 1e-18);
  // Torque on a: (0.05 n) x F_s = 0.05 * F_s along +y.
  EXPECT_NEAR(c.torqueOnA.y, 0.05 * 0.5e6 * (1e-6 + 1e-8), 1e-12);
  // Slip: a history of 1 mm would give 500 N > mu F_n = 30 N: capped at 30 N, history = 30/K_s.
  c = evaluateContact(law, law.kn, 1.0, n, 1e-4, Vec3{}, Vec3{1e-3, 0, 0}, dt, 0.05, 0.05);
  EXPECT_NEAR(c.forceOnA.x, 30.0, 1e-9);
  EXPECT_NEAR(c.history.x, 30.0 / 0.5e6, 1e-15);
}

TEST(ForceLaw, ContactStiffnessFromModulus) {
  ContactLaw law;
  law.modulus = 10e6;
  // K_n = E pi rmin^2 / (ri + rj): r = 5 mm -> 10e6 * pi * 25e-6 / 0.01 = 78539.8 N/m
  EXPECT_NEAR(law.normalStiffness(0.005, 0.005), 10e6 * M_PI * 25e-6 / 0.01, 1e-6);
  law.modulus = 0.0;
  law.kn = 2.6e7;
  EXPECT_EQ(law.normalStiffness(0.016, 0.05), 2.6e7);
}

TEST(ForceLaw, BondAxialForceAndStress) {
  BondLaw law;
  law.kn = 2.6e7;
  law.ksRatio = 0.5;
  law.lambda = 1.0;
  law.sigmaB = 0.5e6;
  law.tauB = 0.5e6;
  BondPair p{};
  const double r = 0.016;
  p.ra = p.rb = r;
  p.ma = p.mb = 1.0;
  p.Ia = p.Ib = 1e-4;
  p.xa = {0, 0, 0};
  p.xb = {2 * r + 1e-5, 0, 0}; // stretched by 10 um
  const BondForce f = evaluateBond(law, p, 2 * r, BondIncrement{}, 1e-6);
  // kn_bar = K_n / A, so F_n = K_n * 1e-5 = 260 N (tension, pulls a towards +x).
  EXPECT_NEAR(f.forceOnA.x, 260.0, 1e-6);
  const double A = M_PI * r * r;
  EXPECT_NEAR(f.sigma, 260.0 / A, 1e-3);
  EXPECT_FALSE(f.broken); // 323 kPa < 500 kPa
}

TEST(ForceLaw, BondShearIncrementAndMoments) {
  BondLaw law;
  law.modulus = 1e7;
  law.ksRatio = 0.5;
  law.lambda = 0.8;
  law.sigmaB = law.tauB = 1e12;
  const double r = 0.01, dt = 1e-6;
  BondPair p{};
  p.ra = p.rb = r;
  p.ma = p.mb = 0.004;
  p.Ia = p.Ib = 0.4 * 0.004 * r * r;
  p.xb = {2 * r, 0, 0};
  p.vb = {0, 0.1, 0};     // b slides +y at 0.1 m/s
  p.wb = {0.2, 0.0, 3.0}; // b twists about x and bends about z
  const BondForce f = evaluateBond(law, p, 2 * r, BondIncrement{}, dt);
  const BondSection s = bondSection(law, r, r);
  EXPECT_NEAR(s.R, 0.8 * r, 1e-15);
  EXPECT_NEAR(s.knBar, 1e7 / (2 * r), 1e-6);
  // Relative velocity of b's bond point: v_b + w_b x (-r n) = (0, 0.1, 0) + (0.2,0,3) x (-0.01,0,0)
  // = (0, 0.1 - 0.03, 0) = (0, 0.07, 0); shear increment = ks_bar A * 0.07 * dt on a (+y).
  EXPECT_NEAR(f.state.shear.y, s.ksBar * s.A * 0.07 * dt, 1e-15);
  EXPECT_NEAR(f.state.twist, s.ksBar * s.J * 0.2 * dt, 1e-18);
  EXPECT_NEAR(f.state.bending.z, s.knBar * s.I * 3.0 * dt, 1e-18);
  // Moments: torque on a = d_a n x F_s + M; on b = d_b n x F_s - M.
  EXPECT_NEAR(f.torqueOnA.z, r * f.state.shear.y + f.state.bending.z, 1e-18);
  EXPECT_NEAR(f.torqueOnB.z, r * f.state.shear.y - f.state.bending.z, 1e-18);
  EXPECT_NEAR(f.torqueOnA.x, f.state.twist, 1e-20);
  // sigma = F_n/A + |M_s| R / I, tau = |F_s|/A + |M_n| R / J
  EXPECT_NEAR(f.sigma, 0.0 + std::fabs(f.state.bending.z) * s.R / s.I, 1e-9);
  EXPECT_NEAR(f.tau, std::fabs(f.state.shear.y) / s.A + std::fabs(f.state.twist) * s.R / s.J, 1e-9);
}

TEST(ForceLaw, WallGeometryPlaneAndCylinder) {
  Wall plane;
  plane.type = WallType::Plane;
  plane.axis = {0, 0, 1};
  WallContact c = wallContact(plane, Vec3{0, 0, 0}, Vec3{1, 2, 0.009}, 0.01);
  EXPECT_NEAR(c.overlap, 0.001, 1e-15);
  EXPECT_NEAR(c.normal.z, -1.0, 1e-15);
  EXPECT_NEAR(c.lever, 0.009, 1e-15);
  Wall cyl;
  cyl.type = WallType::Cylinder;
  cyl.axis = {0, 1, 0};
  cyl.radius = 0.02;
  // Sphere of radius 0.01 at 0.029 from the axis of a 0.02 cylinder: overlap 1 mm, normal towards the axis.
  c = wallContact(cyl, Vec3{0, 0, 0}, Vec3{0, 5, 0.029}, 0.01);
  EXPECT_NEAR(c.overlap, 0.001, 1e-12);
  EXPECT_NEAR(c.normal.z, -1.0, 1e-15);
  EXPECT_NEAR(c.lever, 0.009, 1e-12);
  cyl.halfLength = 1.0;
  EXPECT_LE(wallContact(cyl, Vec3{0, 0, 0}, Vec3{0, 5, 0.029}, 0.01).overlap, 0.0);
}

TEST(IceMaterial, BrineVolumeAndStrengthReduction) {
  // Eq. 6 and Eq. 5 at S = 6 ppt, T = -10 C: v_b = 6 (0.532 + 4.9185) / 1000 = 0.032703, beta = 0.460.
  const double vb = brineVolumeFraction(6.0, -10.0);
  EXPECT_NEAR(vb, 0.032703, 1e-6);
  EXPECT_NEAR(brineStrengthReduction(vb), 0.460, 5e-4);
  EXPECT_THROW(brineVolumeFraction(6.0, 0.0), std::invalid_argument);
  EXPECT_THROW(brineVolumeFraction(6.0, 2.0), std::invalid_argument);
}
