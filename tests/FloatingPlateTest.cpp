// The bonded sheet as a floating plate. A point load P at the centre of a wide floating plate of
// flexural rigidity D on water (foundation modulus k) deflects it by Hertz's
//   w0 = P / (8 sqrt(k D)),
// with the characteristic length l = (D / k)^(1/4) setting the shape of the dish. For each packing
// the code offers, the test derives D of its lattice from the bond laws and k from the spheres'
// waterplane, builds a sheet 8 l wide, puts a heavy ball on its centre particle and measures the
// time-averaged deflection.
//
// D of a monolayer. Bending the sheet to a curvature tensor K (w = x.K.x / 2) with the particles
// turning with the slope leaves every bond without shear and gives a bond of length L along n the
// relative rotation L (n.K.n) about its in-plane normal (bending, stiffness k_b = kn_bar I) and
// L (t.K.n) about n (twist, k_t = ks_bar J = 2 (K_s/K_n) k_b). Its energy is
//   L^2 [k_b (n.K.n)^2 + k_t (t.K.n)^2] / 2.
// Summed over the bonds per area and compared with the plate's (D/2)[(tr K)^2 - 2(1 - nu) det K]:
//   hexagonal (3 bonds per particle, directions 0, 60, 120 deg):  D = sqrt(3) (3 k_b + k_t) / 4
//   square (2 bonds per particle, 0 and 90 deg):                 D = k_b (bending about the rows)
//   random (bonds of every direction):    D = sum over bonds L^2 (3 k_b + k_t) / 8 / area
// With K_s/K_n = 0.5, k_t = k_b: the hexagonal and the square sheets are isotropic with nu = 0
// (square: twisting rigidity k_t = D (1 - nu) with nu = 0). For the random sheet the sum is the
// affine value, an upper bound: its particles may turn and shift off the affine field.
//
// D of layers. A simple-cubic sheet of n layers a apart (z_l from the mid-plane) bent with the
// sections plane (Kirchhoff: each particle moves by -z grad w and turns with the slope) stretches
// its in-plane bonds by a z (n.K.n) and shears them by a z (t.K.n); its vertical bonds turn and
// move as rigid pairs. With the axial and shear springs kn_bar A and ks_bar A of a bond:
//   D = sum_l (kn_bar A z_l^2 + k_b)      (bending about the rows, no coupling: D_12 = 0)
//   H = sum_l (ks_bar A z_l^2 + k_t)      (twisting, H = D_12 + 2 D_66)
// one layer: D = H = k_b; two layers (z = +-a/2, A a^2 = 16 I): D = 10 k_b, H = 6 k_b, so the
// two-layer sheet is orthotropic with a softer twist. A point load on an orthotropic plate on
// water deflects it by w0 = (P / 4 pi^2) int dxi deta / (k + D (xi^4 + eta^4) + 2 H xi^2 eta^2),
// which in polar wavenumbers is
//   w0 = (P / 16 pi) int_0^2pi dphi / sqrt(k D_phi),   D_phi = D + (H - D) sin^2(2 phi) / 2,
// Hertz's P / (8 sqrt(k D)) when H = D. (This D is the affine value, an upper bound, as for the
// random sheet: the vertical bonds' shear under the plate's transverse shear adds compliance of
// order (h / l)^2.)
//
// Hexagonal layers in cylindrical bending (K = kappa e_x e_x, no strain across): a layer at z is
// strained affinely by eps = z kappa along x (each particle a centre of symmetry, so the affine
// field is in equilibrium, and the particles do not turn about z). Its bonds at 0, 60 and 120 deg
// stretch by a eps cos^2(theta) and shear by a eps cos(theta) sin(theta): per particle (area
// sqrt(3) a^2 / 2) the energy is (a eps)^2 (kn (9/8) + ks (3/8)) / 2, so the layer's in-plane
// modulus is C11 = (9 kn + 3 ks) / (4 sqrt 3), kn = kn_bar A, ks = ks_bar A, and
//   D = sum_l (C11 z_l^2 + sqrt(3) (3 k_b + k_t) / 4);
// two layers (K_s / K_n = 0.5): D = (21 / (8 sqrt 3)) kn a^2 / 2 + 2 sqrt(3) k_b = 15.59 k_b.
//
// k of spheres. Each sphere the waterline cuts floats with its centre a depth d below it (|d| < r);
// lowered by dw it displaces rho_w pi (r^2 - d^2) dw more, so k = rho_w g sum pi (r^2 - d^2) / area
// over those spheres (of a sheet of two layers, the upper layer's).
#include "TestScenes.hpp"
#include "src/analysis/Iso19906.hpp"
#include "src/config/CaseConfig.hpp"
#include "src/geometry/Builders.hpp"
#include "src/physics/CaseLaws.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <utility>

using namespace icedem;

namespace {

struct PlateMeasure {
  double D = 0, H = 0, k = 0, l = 0, w0Analytic = 0, w0 = 0, lFromProfile = 0;
  int particles = 0;
};

/// The waterplane area of a floating sheet: sum of pi (r^2 - d^2) over the spheres the waterline
/// cuts (see the file comment).
double waterplane(const Scene &s) {
  double wp = 0.0;
  for (const auto &q : s.particles) {
    const double d = -q.x.z; // centre below the waterline
    if (std::fabs(d) < q.radius)
      wp += M_PI * (q.radius * q.radius - d * d);
  }
  return wp;
}

/// D and H of a simple-cubic sheet of `layers` layers (see the file comment).
std::pair<double, double> cubicLayersRigidity(const Scene &s, const SimParams &p, int layers) {
  const double r = s.particles[0].radius, a = 2.0 * r;
  const BondSection sec = bondSection(p.bond, r, r);
  const double kb = sec.knBar * sec.I, kt = p.bond.ksRatio * sec.knBar * sec.J;
  double D = 0.0, H = 0.0;
  for (int l = 0; l < layers; ++l) {
    const double z = (l - 0.5 * (layers - 1)) * a;
    D += sec.knBar * sec.A * z * z + kb;
    H += sec.ksBar * sec.A * z * z + kt;
  }
  return {D, H};
}

/// D of a hexagonal sheet of `layers` layers in cylindrical bending (see the file comment).
double hexLayersRigidity(const Scene &s, const SimParams &p, int layers) {
  const double r = s.particles[0].radius, a = 2.0 * r;
  const BondSection sec = bondSection(p.bond, r, r);
  const double kb = sec.knBar * sec.I, kt = p.bond.ksRatio * sec.knBar * sec.J;
  const double kn = sec.knBar * sec.A, ks = sec.ksBar * sec.A;
  const double c11 = (9.0 * kn + 3.0 * ks) / (4.0 * std::sqrt(3.0)); // in-plane, per unit strain
  double D = 0.0;
  for (int l = 0; l < layers; ++l) {
    const double z = (l - 0.5 * (layers - 1)) * a;
    D += c11 * z * z + std::sqrt(3.0) * (3.0 * kb + kt) / 4.0;
  }
  return D;
}

/// The orthotropic point-load deflection per unit load (see the file comment), by the midpoint
/// rule over phi (the integrand is smooth and periodic: 720 points converge to 1e-12).
double orthotropicW0PerLoad(double k, double D, double H) {
  const int n = 720;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double phi = (i + 0.5) * 2.0 * M_PI / n, s2 = std::sin(2.0 * phi);
    sum += 1.0 / std::sqrt(k * (D + (H - D) * 0.5 * s2 * s2));
  }
  return sum * (2.0 * M_PI / n) / (16.0 * M_PI);
}

/// D of two layers over D of one at the same K_n: square 10 k_b / k_b, hexagonal
/// 15.59 k_b / (sqrt(3) k_b) = 9.0 (see the file comment and hexLayersRigidity).
double twoLayerSoftening(const std::string &packing) { return packing == "hex" ? 9.0 : 10.0; }

/// A floating sheet of 0.1 m spheres (K_n 3e6 N/m, K_s / K_n = 0.5) on fresh water, its bonds and
/// the water damping its ringing (bond damping ratio 0.3, drag coefficient 2). Two layers take
/// K_n / twoLayerSoftening(packing), so that their D is the single layer's and the sheet the same size.
CaseConfig floatingSheet(const std::string &packing, int layers = 1) {
  CaseConfig c;
  c.ice.diameter = 0.1;
  c.ice.kn = layers == 1 ? 3.0e6 : 3.0e6 / twoLayerSoftening(packing);
  c.plate.layers = layers;
  c.ice.ksRatio = 0.5;
  c.bond.dampingRatio = 0.3;
  c.water.present = true;
  c.water.density = 1000.0;
  c.water.drag = 2.0;
  c.plate.present = true;
  c.plate.packing = packing;
  c.plate.floating = true;
  return c;
}

/// Rigidity of the sheet's lattice (see the file comment) from the built scene's bonds.
double latticeRigidity(const std::string &packing, const Scene &s, const SimParams &p, double area) {
  const BondSection sec = bondSection(p.bond, s.particles[0].radius, s.particles[0].radius);
  const double kb = sec.knBar * sec.I, kt = p.bond.ksRatio * sec.knBar * sec.J;
  if (packing == "hex")
    return std::sqrt(3.0) * (3.0 * kb + kt) / 4.0;
  if (packing == "cubic")
    return kb;
  double sum = 0.0;
  for (const auto &b : s.bonds) {
    const SceneParticle &a = s.particles[b.i], &c = s.particles[b.j];
    const BondSection bs = bondSection(p.bond, a.radius, c.radius);
    const double L = norm(c.x - a.x);
    sum += L * L * (3.0 * bs.knBar * bs.I + p.bond.ksRatio * bs.knBar * bs.J) / 8.0;
  }
  return sum / area;
}

PlateMeasure pointLoadOnFloatingSheet(const std::string &packing, int layers = 1) {
  // A sheet of 0.1 m spheres whose characteristic length is about 8 diameters: K_n = 3e6 N/m
  // gives the hexagonal lattice D = 3.25 kN m and l = 0.81 m on fresh water.
  CaseConfig c = floatingSheet(packing, layers);
  c.bond.sigmaBMax = 1e12; // no bond may break: the plate is elastic
  const double r = 0.5 * c.ice.diameter;
  // First pass on a small sheet for D and k, then the sheet 8 l wide.
  PlateMeasure m;
  for (int pass = 0; pass < 2; ++pass) {
    const double side = pass == 0 ? 1.0 : 8.0 * m.l;
    c.plate.length = c.plate.width = side;
    const Scene s = buildScene(c);
    const SimParams p = buildParams(c, s);
    const double area = side * side;
    m.k = c.water.density * 9.81 * waterplane(s) / area;
    if (layers == 1)
      m.D = m.H = latticeRigidity(packing, s, p, area);
    else
      std::tie(m.D, m.H) = cubicLayersRigidity(s, p, layers);
    m.l = std::pow(m.D / m.k, 0.25);
  }
  Scene s = buildScene(c);
  SimParams p = buildParams(c, s);
  // The centre particle, and a heavy ball resting on it (touching, at rest).
  const Vec3 mid{0.5 * c.plate.length, 0.5 * c.plate.width, 0.0};
  int centre = 0; // the top particle nearest the centre
  for (size_t i = 0; i < s.particles.size(); ++i) {
    const Vec3 a = s.particles[i].x - mid, b = s.particles[centre].x - mid;
    const double da = a.x * a.x + a.y * a.y, db = b.x * b.x + b.y * b.y;
    if (da < db || (da == db && a.z > b.z))
      centre = int(i);
  }
  const SceneParticle &cp = s.particles[centre];
  const double ballR = r, P = 60.0; // N: w0 about 1.5 mm, 3% of the radius (linear buoyancy)
  const double ballDensity = P / 9.81 / (4.0 / 3.0 * M_PI * ballR * ballR * ballR);
  s.particles.push_back(test::sphere({cp.x.x, cp.x.y, cp.x.z + cp.radius + ballR}, {}, ballR, ballDensity));
  m.particles = int(s.particles.size()) - 1;
  m.w0Analytic = layers == 1 ? P / (8.0 * std::sqrt(m.k * m.D)) : P * orthotropicW0PerLoad(m.k, m.D, m.H);

  Simulation sim(p, s);
  const HostParticles start = sim.hostParticles();
  // The ball's weight comes on at once: the sheet rings about its static dish (period
  // 2 pi sqrt(rho h / k), about 0.6 s) and radiates the ringing outwards. The mean over 1-2 s
  // after loading, before what the free edges 4 l away reflect comes back to the centre: on a
  // sheet 11 l wide the same measure moves by 0.3% (cubic: +1.7% against +2.0%), while averaging
  // 2-4 s on the 8 l sheet adds the reflections (+3.9%).
  sim.advance((long long)(1.0 / p.dt));
  const int samples = 100;
  const long long every = (long long)(0.01 / p.dt);
  std::vector<double> mean(s.particles.size(), 0.0);
  for (int k = 0; k < samples; ++k) {
    sim.advance(every);
    const HostParticles h = sim.hostParticles();
    for (size_t i = 0; i < h.x.size(); ++i)
      mean[i] += (start.x[i].z - h.x[i].z) / samples;
  }
  m.w0 = mean[centre];
  // l from the profile: Hertz's dish w(r) = -(4 / pi) w0 kei(r / l) falls to w0 / 2 at
  // r = 1.3018 l (kei by its power series). The radius where the particles' mean deflection,
  // binned along the radius in rings of half a diameter, crosses w0 / 2 (linear interpolation).
  const double dr = r;
  const int bins = int(0.5 * c.plate.length / dr);
  std::vector<double> sum(size_t(bins), 0.0), n(size_t(bins), 0.0);
  for (int i = 0; i < m.particles; ++i) {
    const Vec3 a = start.x[size_t(i)] - mid;
    const int b = int(std::sqrt(a.x * a.x + a.y * a.y) / dr);
    if (b < bins) {
      sum[size_t(b)] += mean[size_t(i)];
      n[size_t(b)] += 1.0;
    }
  }
  double rPrev = 0.0, wPrev = m.w0;
  for (int b = 0; b < bins; ++b) {
    if (n[size_t(b)] == 0.0)
      continue;
    const double rb = (b + 0.5) * dr, wb = sum[size_t(b)] / n[size_t(b)];
    if (wb <= 0.5 * m.w0) {
      m.lFromProfile = (rPrev + (rb - rPrev) * (wPrev - 0.5 * m.w0) / (wPrev - wb)) / 1.3018;
      break;
    }
    rPrev = rb;
    wPrev = wb;
  }
  return m;
}

void expectHertzPlate(const std::string &packing) {
  const PlateMeasure m = pointLoadOnFloatingSheet(packing);
  std::printf("floating plate (%s): %d particles, D = %.1f N m, k = %.0f N/m^3, l = %.3f m; w0 = %.4f mm against "
              "P / (8 sqrt(k D)) = %.4f mm (%+.1f%%); l from the profile %.3f m (%+.1f%%)\n",
              packing.c_str(), m.particles, m.D, m.k, m.l, 1e3 * m.w0, 1e3 * m.w0Analytic,
              100.0 * (m.w0 / m.w0Analytic - 1.0), m.lFromProfile, 100.0 * (m.lFromProfile / m.l - 1.0));
  EXPECT_NEAR(m.w0, m.w0Analytic, 0.05 * m.w0Analytic);
  EXPECT_NEAR(m.lFromProfile, m.l, 0.05 * m.l);
}

} // namespace

TEST(FloatingPlate, HexSheetDeflectsAsHertzPlate) { expectHertzPlate("hex"); }
TEST(FloatingPlate, CubicSheetDeflectsAsHertzPlate) { expectHertzPlate("cubic"); }
TEST(FloatingPlate, RandomSheetDeflectsAsHertzPlate) { expectHertzPlate("random"); }
// Two layers: the affine D and H are upper bounds of the lattice's stiffness (the Kirchhoff field
// is one the sheet may take; the one it takes has no more energy), so the sheet deflects at least
// the orthotropic plate's w0, less the 2% that the measure reads below the static value on the
// single layers (their w0 comes out 1-2% above, never below). It deflects more: 2.756 mm against
// 2.374 mm (+16%, 2-core x86-64, OpenMP). Estimates of what the affine field leaves out: the
// layers slide on their vertical bonds at waves shorter than about a (+4.5% on the integral for
// w0) and the plate's transverse shear (+3.6%); the rest is not accounted for, so the test bounds
// w0 from below only. The strength, which the model rules use, is checked to 1% by the edge load.
TEST(FloatingPlate, TwoLayerCubicSheetIsNoStifferThanItsOrthotropicPlate) {
  const PlateMeasure m = pointLoadOnFloatingSheet("cubic", 2);
  std::printf("floating plate (cubic, 2 layers): %d particles, D = %.1f N m, H = %.1f N m, k = %.0f N/m^3, "
              "l = %.3f m; w0 = %.4f mm against the affine orthotropic plate's %.4f mm (%+.1f%%)\n",
              m.particles, m.D, m.H, m.k, m.l, 1e3 * m.w0, 1e3 * m.w0Analytic, 100.0 * (m.w0 / m.w0Analytic - 1.0));
  EXPECT_GE(m.w0, 0.98 * m.w0Analytic);
}

// A floating strip loaded along its free edge breaks where Hetenyi's semi-infinite beam on an
// elastic foundation has its largest moment. An edge line load q gives
//   M(x) = -(q / beta) exp(-beta x) sin(beta x),  beta = 1 / (sqrt(2) l),
// largest at beta x = pi / 4: M_max = 0.3224 q / beta = 0.4559 q l. Cylindrical bending of a
// monolayer whose particles turn with the slope bends the bonds along x by a kappa (a the row
// spacing) and, in the hexagonal lattice, those at +-60 deg by a kappa / 4 (twist 0.433 a kappa):
// the bonds along x fail first, at k_b a kappa R / I = sigma_b, so the sheet's moment capacity
// per width is m_f = D kappa_f = D sigma_b I / (R k_b a):
//   square:  m_f = sigma_b I / (R a)            (D = k_b; sigma_f = 6 m_f / h^2 = 0.589 sigma_b)
//   hexagonal: m_f = sqrt(3) sigma_b I / (R a)  (D = sqrt(3) k_b; sigma_f = 1.02 sigma_b)
//   two cubic layers: the outer layer's bonds along x carry kn_bar a kappa (a / 2) axially and
//   kn_bar a kappa R in bending, so kappa_f = sigma_b / (kn_bar a^2) and
//            m_f = 10 sigma_b I / a^2          (D = 10 k_b; sigma_f = 6 m_f / (2a)^2 = 0.736 sigma_b,
//                                               the regular bending beam's 0.75-0.79 sigma_b)
// and the strip breaks at q_f = m_f / (0.4559 l). The shear of the bonds near the edge adds
// tau = q a / A, 5% of the bending stress there and zero where the moment peaks.
//
// The load: a cylinder over the edge column pushed down at 1 mm/s, so that the load rises over
// about 3 s, five periods of the strip's heave (0.6 s): the dynamic part of the response to a
// ramp is about 1 / (omega t) = 3% of the static one. The measured load is the cylinder's force
// averaged over the 10 ms before the first bond breaks. Tolerance 10%: the ramp's 3%, the lattice's
// deflection error of the point-load test (up to 2%), and the particle rows: the largest moment
// falls between two rows 6 diameters from the edge, where the moment is within 1% of its peak.
namespace {

struct EdgeBreak {
  double qMeasured = 0, qAnalytic = 0, xBreak = 0, xAnalytic = 0;
  double mf = 0, mfIso = 0; // the moment capacity derived here, and icedem iso's sigma_f h^2 / 6
};

EdgeBreak edgeLoadedStrip(const std::string &packing, int layers = 1) {
  CaseConfig c = floatingSheet(packing, layers);
  // Pa: the strip breaks at an edge deflection of about 3 mm (two layers: the stiffness divided by
  // twoLayerSoftening and twice the lever arm, so 2 / twoLayerSoftening of the strength for the
  // same deflection)
  c.bond.sigmaBMax = layers == 1 ? 1430.0 : 1430.0 * 2.0 / twoLayerSoftening(packing);
  c.plate.length = 3.2; // four characteristic lengths
  c.plate.width = 0.4;
  const double r = 0.5 * c.ice.diameter, a = c.ice.diameter;
  Scene probe = buildScene(c);
  const SimParams p0 = buildParams(c, probe);
  // D, k and l of the lattice as in the point-load test.
  const double wp = waterplane(probe);
  double xMin = 1e9, yMin = 1e9, yMax = -1e9, zTop = -1e9;
  for (const auto &q : probe.particles) {
    xMin = std::min(xMin, q.x.x);
    yMin = std::min(yMin, q.x.y);
    yMax = std::max(yMax, q.x.y);
    zTop = std::max(zTop, q.x.z + q.radius);
  }
  const double area = c.plate.length * c.plate.width;
  const double k = c.water.density * 9.81 * wp / area;
  const double D = layers == 1 ? latticeRigidity(packing, probe, p0, area)
                               : (packing == "hex" ? hexLayersRigidity(probe, p0, layers)
                                                   : cubicLayersRigidity(probe, p0, layers).first);
  const double l = std::pow(D / k, 0.25);
  const BondSection sec = bondSection(p0.bond, r, r);
  // The bonds along x of the outer layer (z_out = (n - 1) a / 2 from the mid-plane) fail first:
  // kn_bar a kappa z_out (axial) + kn_bar a kappa R (bending) = sigma_b.
  const double zOut = 0.5 * (layers - 1) * a;
  const double mf = D * p0.bond.sigmaB / (sec.knBar * a * (zOut + sec.R));
  EdgeBreak out;
  out.mf = mf;
  const double thickness = layers * a;
  if (packing != "random")
    out.mfIso = latticeFlexuralFactor(packing, layers, c.bond.radiusRatio, c.ice.ksRatio) * p0.bond.sigmaB * thickness *
                thickness / 6.0;
  out.qAnalytic = mf / (0.4559 * l);
  out.xAnalytic = M_PI / 4.0 * std::sqrt(2.0) * l;
  // The loader over the edge column (x = xMin), just clear of it, across the whole strip.
  WallConfig w;
  w.name = "loader";
  w.type = "cylinder";
  w.radius = r;
  w.axis = {0.0, 1.0, 0.0};
  w.halfLength = 0.5 * (yMax - yMin) + a;
  w.point = {xMin, 0.5 * (yMin + yMax), zTop + r + 1e-6};
  w.velocity = {0.0, 0.0, -1.0e-3};
  c.walls.push_back(w);
  const Scene s = buildScene(c);
  const SimParams p = buildParams(c, s);
  Simulation sim(p, s);
  const HostParticles initial = sim.hostParticles();
  const long long every = std::max(1LL, (long long)(0.01 / p.dt));
  std::vector<double> forces;
  const long long bonds0 = sim.intactBonds();
  for (int k10 = 0; k10 < 600 && sim.intactBonds() == bonds0; ++k10) { // at most 6 s
    double sum = 0.0;
    for (long long n = 0; n < every; ++n) {
      sim.step();
      sum += sim.wallForces()[2];
    }
    forces.push_back(sum / double(every));
  }
  EXPECT_LT(sim.intactBonds(), bonds0) << "the strip did not break in 6 s";
  // The load over the strip's width: the cylinder's force over the edge row's extent (rows a apart).
  const double width = (yMax - yMin) + a;
  out.qMeasured = forces.size() >= 2 ? forces[forces.size() - 2] / width : 0.0;
  // Where it broke: the mean distance from the loaded edge of the particles that lost a bond.
  const HostParticles h = sim.hostParticles();
  double xs = 0.0;
  int n = 0;
  for (size_t i = 0; i < h.x.size(); ++i)
    if (h.intactBonds[i] < initial.intactBonds[i]) {
      xs += h.x[i].x - xMin;
      ++n;
    }
  out.xBreak = n ? xs / n : 0.0;
  return out;
}

void expectEdgeBreak(const std::string &packing, int layers = 1) {
  const EdgeBreak b = edgeLoadedStrip(packing, layers);
  std::printf(
      "edge-loaded strip (%s, %d layer(s)): breaks at q = %.3f N/m against m_f / (0.4559 l) = %.3f N/m (%+.1f%%), "
      "%.3f m from the edge against pi l / (2 sqrt 2) = %.3f m\n",
      packing.c_str(), layers, b.qMeasured, b.qAnalytic, 100.0 * (b.qMeasured / b.qAnalytic - 1.0), b.xBreak,
      b.xAnalytic);
  EXPECT_NEAR(b.qMeasured, b.qAnalytic, 0.10 * b.qAnalytic);
  // the flexural strength icedem iso and the summaries take for this sheet is the one it breaks at
  EXPECT_NEAR(b.mfIso, b.mf, 1e-9 * b.mf);
  // The crack runs across the strip between the two rows either side of the largest moment.
  EXPECT_NEAR(b.xBreak, b.xAnalytic, 0.1);
}

} // namespace

TEST(FloatingPlate, EdgeLoadedCubicStripBreaksAtItsOwnStrength) { expectEdgeBreak("cubic"); }
TEST(FloatingPlate, EdgeLoadedHexStripBreaksAtItsOwnStrength) { expectEdgeBreak("hex"); }
TEST(FloatingPlate, EdgeLoadedTwoLayerCubicStripBreaksAtItsOwnStrength) { expectEdgeBreak("cubic", 2); }
// Two hexagonal layers: their bonds along x in the outer layer fail first, as in the square
// layers (those at +-60 deg stretch a quarter as much), so m_f = D sigma_b / (kn_bar a^2) with
// D = 15.59 k_b: sigma_f = 6 m_f / (2a)^2 = 1.148 sigma_b. (Unlike the square layers, these couple
// the two directions, C12 = sqrt(3) (kn - ks) / 4: the narrow strip, free to curve across, has
// D - D12^2 / D = 1.2% less, inside the tolerance.)
TEST(FloatingPlate, EdgeLoadedTwoLayerHexStripBreaksAtItsOwnStrength) { expectEdgeBreak("hex", 2); }

// The random plate has no analytic moment capacity: its bonds run in every direction (those
// oblique to the crack bend less per unit curvature and carry the moment on shorter arms) and
// its radii spread (1 +- 0.1) D / 2 gives the smallest pairs the weakest sections, which fail
// first. Measured against the square strip at the same bond strength and sphere size: the random
// strip breaks at about half the edge load (2.07 against 4.09 N/m, 2-core x86-64, OpenMP).
// The test holds it at most 0.8 of the square strip's (the measured 0.50 with room for the
// packing's seed), which a later change to the random plate's builder or bonds must keep or report.
TEST(FloatingPlate, EdgeLoadedRandomStripBreaksBelowTheSquareOne) {
  const EdgeBreak random = edgeLoadedStrip("random"), square = edgeLoadedStrip("cubic");
  std::printf("edge-loaded strip: random breaks at q = %.3f N/m, square at %.3f N/m (%.2fx)\n", random.qMeasured,
              square.qMeasured, random.qMeasured / square.qMeasured);
  EXPECT_GT(random.qMeasured, 0.0);
  EXPECT_LT(random.qMeasured, 0.8 * square.qMeasured);
}
