// The structure model against the analytic damped oscillator, and sphere contact with surfaces
// of revolution (cylinder, upward, downward and combined cone) against hand computation.
#include "kernels/models/WallGeometry.hpp"
#include "src/config/CaseConfig.hpp"
#include "src/geometry/Builders.hpp"
#include "src/structure/StructureModel.hpp"

#include <gtest/gtest.h>

#include <random>

#include <cmath>

using namespace icedem;

// Free decay of M u'' + C u' + K u = 0 from u(0) = u0: u = u0 e^{-xi w t} (cos wd t + xi w / wd sin wd t).
// Newmark's average-acceleration rule has no amplitude error and a period error of
// (w dt)^2 / 12: with 400 steps per period that is 2e-5 of the phase per period.
TEST(StructureModel, FreeDecayMatchesDampedOscillator) {
  const double M = 1000.0, K = 1e7, xi = 0.03, w = std::sqrt(K / M), wd = w * std::sqrt(1 - xi * xi);
  const double dt = 2 * M_PI / w / 400;
  StructureModel s = StructureModel::singleMass(M, xi, K, dt);
  const double u0 = 1e-3;
  Eigen::VectorXd q(2), v(2);
  q << u0, 0.0;
  v << 0.0, 0.0;
  s.setState(q, v);
  double worst = 0.0;
  for (int k = 1; k <= 2000; ++k) { // 5 periods
    s.step(Eigen::Vector3d::Zero());
    const double t = k * dt;
    const double exact = u0 * std::exp(-xi * w * t) * (std::cos(wd * t) + xi * w / wd * std::sin(wd * t));
    worst = std::max(worst, std::fabs(s.displacement()[0] - exact));
  }
  EXPECT_LT(worst, 2e-3 * u0);
  EXPECT_EQ(s.displacement()[1], 0.0);
  EXPECT_EQ(s.displacement()[2], 0.0);
}

// Harmonic force F0 sin(W t): the steady amplitude is (F0 / K) / sqrt((1 - r^2)^2 + (2 xi r)^2).
TEST(StructureModel, HarmonicForcingSteadyAmplitude) {
  const double M = 1000.0, K = 1e7, xi = 0.03, w = std::sqrt(K / M);
  for (double r : {0.5, 1.0, 1.5}) {
    const double W = r * w, F0 = 1e3, dt = 2 * M_PI / W / 400;
    StructureModel s = StructureModel::singleMass(M, xi, K, dt);
    double amplitude = 0.0;
    const int periods = 120, steps = periods * 400; // transients decay as e^{-xi w t}: e^{-22} at 120 periods (r=1)
    for (int k = 1; k <= steps; ++k) {
      s.step(Eigen::Vector3d(0.0, F0 * std::sin(W * k * dt), 0.0));
      if (k > steps - 800)
        amplitude = std::max(amplitude, std::fabs(s.displacement()[1]));
    }
    const double exact = F0 / K / std::sqrt(std::pow(1 - r * r, 2) + std::pow(2 * xi * r, 2));
    EXPECT_NEAR(amplitude, exact, 0.01 * exact) << "r = " << r;
  }
}

namespace {
Wall revolution(const StructureConfig &c) {
  const auto profile = structureProfile(c);
  Wall w;
  w.type = WallType::Revolution;
  w.axis = {0, 0, 1};
  w.profilePoints = int(profile.size());
  for (size_t k = 0; k < profile.size(); ++k) {
    w.profileR[k] = profile[k].first;
    w.profileZ[k] = profile[k].second;
  }
  return w;
}
} // namespace

TEST(RevolutionContact, CylinderAndCones) {
  StructureConfig c;
  c.waterlineDiameter = 0.6;
  c.columnDiameter = 0.2;
  c.top = 0.5;
  c.bottom = -0.2;
  const double r = 0.016;
  // Cylinder R = 0.3: sphere at x = 0.31 (10 mm from the surface): overlap 6 mm, normal -x.
  c.shape = "cylinder";
  WallContact k = wallContact(revolution(c), Vec3{}, Vec3{0.31, 0, 0.0}, r);
  EXPECT_NEAR(k.overlap, 0.006, 1e-12);
  EXPECT_NEAR(k.normal.x, -1.0, 1e-12);
  // Along y as well (the contact is axisymmetric).
  k = wallContact(revolution(c), Vec3{}, Vec3{0, 0.31, 0.0}, r);
  EXPECT_NEAR(k.normal.y, -1.0, 1e-12);
  // Upward cone of 60 deg: surface r(z) = 0.3 - z / tan 60. The sphere at (0.3 + a, 0, 0): distance
  // to the surface line is a sin 60 and the normal points along -(sin 60, 0, cos 60).
  c.shape = "upward_cone";
  c.upwardAngle = 60.0;
  const double a = 0.015, s60 = std::sin(M_PI / 3), c60 = std::cos(M_PI / 3);
  k = wallContact(revolution(c), Vec3{}, Vec3{0.3 + a, 0, 0}, r);
  EXPECT_NEAR(k.overlap, r - a * s60, 1e-12);
  EXPECT_NEAR(k.normal.x, -s60, 1e-12);
  EXPECT_NEAR(k.normal.z, -c60, 1e-12);
  // Downward cone of 45 deg: r(z) = 0.3 + z; the normal points along -(sin 45, 0, -cos 45).
  c.shape = "downward_cone";
  c.downwardAngle = 45.0;
  k = wallContact(revolution(c), Vec3{}, Vec3{0.3 + a, 0, 0}, r);
  EXPECT_NEAR(k.overlap, r - a * std::sin(M_PI / 4), 1e-12);
  EXPECT_NEAR(k.normal.x, -std::sin(M_PI / 4), 1e-12);
  EXPECT_NEAR(k.normal.z, std::cos(M_PI / 4), 1e-12);
  // A centre inside the solid is pushed out: overlap r + depth.
  c.shape = "cylinder";
  k = wallContact(revolution(c), Vec3{}, Vec3{0.295, 0, 0}, r);
  EXPECT_NEAR(k.overlap, r + 0.005, 1e-12);
  EXPECT_NEAR(k.normal.x, -1.0, 1e-12); // from the centre towards the wall, so the force points +x
}

namespace {
/// The combined cone of the neck tests: 0.6 m at the waterline, 0.2 m column, 60 / 45 deg,
/// junction at z = -0.1 m, from z = -1 to 1 m.
StructureConfig combinedCone() {
  StructureConfig c;
  c.shape = "combined_cone";
  c.waterlineDiameter = 0.6;
  c.columnDiameter = 0.2;
  c.upwardAngle = 60.0;
  c.downwardAngle = 45.0;
  c.junction = -0.1;
  c.top = 1.0;
  c.bottom = -1.0;
  return c;
}
} // namespace

// Combined cone: downward 45 deg below the junction at z = -0.1, upward 60 deg above it, waterline
// radius 0.3 on the upward part, column radius 0.1. Upper neck where the upward cone meets the
// column: z_n = z_j + (R_j - 0.1) tan 60. A sphere in the concave corner of that neck touches the
// nearer of the two faces.
TEST(RevolutionContact, CombinedConeNeck) {
  const StructureConfig c = combinedCone();
  const double t60 = std::tan(M_PI / 3), Rj = 0.3 + 0.1 / t60, zn = -0.1 + (Rj - 0.1) * t60;
  const Wall w = revolution(c);
  ASSERT_EQ(w.profilePoints, 7);
  EXPECT_NEAR(w.profileR[3], Rj, 1e-12);
  EXPECT_NEAR(w.profileZ[4], zn, 1e-12);
  // Just above the neck, 5 mm from the column and further from the cone: the column face acts.
  const double r = 0.016;
  WallContact k = wallContact(w, Vec3{}, Vec3{0.105, 0, zn + 0.03}, r);
  EXPECT_NEAR(k.overlap, r - 0.005, 1e-12);
  EXPECT_NEAR(k.normal.x, -1.0, 1e-12);
  // Just below the neck on the cone face: distance along the cone's normal.
  const double a = 0.01;
  const double zc = zn - 0.05, rc = Rj - (zc + 0.1) / t60; // a point of the upward cone face
  const Vec3 outward{std::sin(M_PI / 3), 0, std::cos(M_PI / 3)};
  k = wallContact(w, Vec3{}, Vec3{rc, 0, zc} + a * outward, r);
  EXPECT_NEAR(k.overlap, r - a, 1e-9);
  EXPECT_NEAR(k.normal.x, -outward.x, 1e-9);
  EXPECT_NEAR(k.normal.z, -outward.z, 1e-9);
  // At the widest section (junction), radially outside by 8 mm: the nearest point is the rim.
  k = wallContact(w, Vec3{}, Vec3{Rj + 0.008, 0, -0.1}, r);
  EXPECT_NEAR(k.overlap, r - 0.008, 1e-12);
}

// The bounding-cylinder rejection of a surface of revolution changes no contact: on random
// sphere centres around a combined cone (inside, near and far), the contact with bounds equals
// the one without, bit for bit, and some of the centres touch.
TEST(RevolutionContact, BoundingCylinderRejectsOnlyNonContacts) {
  const StructureConfig c = combinedCone();
  const Wall plain = revolution(c);
  Wall bounded = plain;
  setRevolutionBounds(bounded);
  ASSERT_GE(bounded.boundRadius, 0.3);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  int touching = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 x{u(rng), u(rng), u(rng)};
    const double r = 0.05;
    const WallContact a = wallContact(plain, Vec3{}, x, r), b = wallContact(bounded, Vec3{}, x, r);
    const bool ta = a.overlap > 0.0, tb = b.overlap > 0.0;
    ASSERT_EQ(ta, tb) << x.x << " " << x.y << " " << x.z;
    if (ta) {
      ++touching;
      EXPECT_EQ(a.overlap, b.overlap);
      EXPECT_EQ(a.normal.x, b.normal.x);
      EXPECT_EQ(a.normal.z, b.normal.z);
    }
  }
  EXPECT_GT(touching, 100);
}
