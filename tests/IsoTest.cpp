// ISO 19906 cone actions (src/analysis/Iso19906.cpp): values worked by hand from the formulas,
// the limits the formulas obey, the range checks and the `icedem iso` command.
//
// The expected numbers were computed independently, step by step, with 30-digit arithmetic
// (python3 with mpmath, its own elliptic integrals) from the formulas of docs/model.md.
#include "../src/analysis/Iso19906.hpp"
#include "CliRun.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace fs = std::filesystem;
using icedem::ConfigError;
using icedem::IsoInputs;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// The stated inputs of the hand-worked cases: a 0.5 m sheet on a 50 deg, 10 m cone.
IsoInputs handCase(bool upward) {
  IsoInputs in;
  in.h = 0.5;                  // m
  in.sigmaF = 5.0e5;           // Pa
  in.E = 5.0e9;                // Pa
  in.nu = 0.3;                 //
  in.rhoI = 900.0;             // kg/m^3
  in.rhoW = 1025.0;            // kg/m^3
  in.g = 9.81;                 // m/s^2
  in.alphaDeg = 50.0;          // deg
  in.D = 10.0;                 // m (waterline w)
  in.DT = 4.0;                 // m
  in.mu = 0.1;                 // ice-cone
  in.upward = upward;          //
  in.rubbleHeight = 2.0;       // m (Croasdale h_r)
  in.porosity = 0.3;           // e
  in.rubbleAngleDeg = 35.0;    // theta
  in.rubbleFrictionDeg = 40.0; // phi
  in.cohesion = 1000.0;        // Pa
  in.muIce = 0.15;             // ice-ice
  in.rideUpThickness = 0.5;    // m (Ralston h_r)
  in.yieldY = 2.711;           // Tresca
  return in;
}

void expectRel(double actual, double expected, const char *what) {
  EXPECT_NEAR(actual, expected, 1e-6 * std::fabs(expected)) << what;
}

} // namespace

TEST(Iso, CroasdaleUpwardHandWorked) {
  const auto r = icedem::croasdaleActions(handCase(true));
  expectRel(r.xi, 1.46652753890732, "xi");
  expectRel(r.Lc, 8.68592602986909, "L_c");
  expectRel(r.crackLength, 31.4316634429831, "w + pi^2 L_c / 4");
  expectRel(r.HB, 248144.542366644, "H_B");
  expectRel(r.HP, 4504.63408648641, "H_P");
  expectRel(r.HR, 182689.207990069, "H_R");
  expectRel(r.HL, 82014.7963374844, "H_L");
  expectRel(r.HT, 30326.2111749295, "H_T");
  expectRel(r.denominator, 0.968421074141777, "1 - H_B / (sigma_f l_c h)");
  expectRel(r.FH, 565538.490001336, "F_H");
  expectRel(r.FV, 385631.005894854, "F_V");
}

TEST(Iso, CroasdaleDownwardHandWorked) {
  const auto r = icedem::croasdaleActions(handCase(false));
  expectRel(r.HB, 248144.542366644, "H_B (the foundation is water either way)");
  expectRel(r.HP, 625.643623123113, "H_P");
  expectRel(r.HR, 25373.5011097317, "H_R");
  expectRel(r.HL, 21808.2915439637, "H_L");
  expectRel(r.HT, 4211.97377429577, "H_T");
  expectRel(r.FH, 309951.90050337, "F_H");
  expectRel(r.FV, 211350.88996304, "F_V");
}

TEST(Iso, RalstonUpwardHandWorked) {
  const auto r = icedem::ralstonActions(handCase(true));
  expectRel(r.K, 1.93558109600472, "K(sin 50)");
  expectRel(r.Ek, 1.30553909429779, "E(sin 50)");
  expectRel(r.G, 1.005525, "G");
  expectRel(r.x, 1.47825134305608, "x");
  expectRel(r.A1, 1.78872911330487, "A1");
  expectRel(r.A2, 0.138623198025264, "A2");
  expectRel(r.A3, 0.393171324933315, "A3");
  expectRel(r.A4, 1.4997970967607, "A4");
  expectRel(r.B1, 0.854616788080896, "B1");
  expectRel(r.B2, 0.0403547162237955, "B2");
  expectRel(r.f, 0.890461197724511, "f");
  expectRel(r.gFun, 2.05390118991304, "g");
  expectRel(r.FHBreaking, 439869.018524952, "breaking part");
  expectRel(r.FHRideUp, 249032.774868777, "ride-up part");
  expectRel(r.FH, 688901.793393729, "F_H");
  expectRel(r.FV, 605789.661906309, "F_V");
}

TEST(Iso, RalstonDownwardHandWorked) {
  const auto r = icedem::ralstonActions(handCase(false));
  expectRel(r.FHBreaking, 439869.018524952, "breaking part");
  expectRel(r.FHRideUp, 30369.8505937533, "ride-down part");
  expectRel(r.FH, 470238.869118705, "F_H");
  expectRel(r.FV, 403952.400729337, "F_V");
}

TEST(Iso, ZeroFrictionGivesTheFrictionlessWedge) {
  for (double alpha : {30.0, 45.0, 60.0, 75.0}) {
    IsoInputs in = handCase(true);
    in.mu = 0.0;
    in.alphaDeg = alpha;
    in.rubbleAngleDeg = 20.0; // below every alpha here
    const double t = std::tan(alpha * kPi / 180.0);
    const auto c = icedem::croasdaleActions(in);
    EXPECT_NEAR(c.xi, t, 1e-12 * t);
    // Every force passes the frictionless face as its normal force: V = H / tan(alpha).
    EXPECT_NEAR(c.FV, c.FH / t, 1e-9 * c.FV);
    in.rideUpThickness = 0.0; // Ralston's breaking part alone
    const auto r = icedem::ralstonActions(in);
    EXPECT_NEAR(r.A4, t, 1e-12 * t);
    // Ralston's pressure p0 cos(theta) round the front half: V = (4 / pi) H / tan(alpha).
    EXPECT_NEAR(r.B1, 4.0 / (kPi * t), 1e-12);
    EXPECT_NEAR(r.FV, 4.0 / kPi * r.FH / t, 1e-9 * r.FV);
  }
}

TEST(Iso, ActionsGrowWithoutBoundAsTheConeTurnsVertical) {
  IsoInputs in = handCase(true);
  in.mu = 0.0; // with friction the face locks before 90 deg (an input error, below)
  // Ralston: A4 = tan(alpha) / (1 - mu g) grows without bound.
  double last = 0.0;
  for (double alpha : {45.0, 60.0, 80.0, 89.0, 89.9, 89.99}) {
    in.alphaDeg = alpha;
    const double r = icedem::ralstonActions(in).FH;
    EXPECT_GT(r, last) << alpha;
    last = r;
  }
  in.alphaDeg = 45.0;
  EXPECT_GT(last, 100.0 * icedem::ralstonActions(in).FH);
  // Croasdale: H_B grows with xi = tan(alpha), and F_H = (...) / (1 - H_B / (sigma_f l_c h))
  // without bound where H_B reaches the sheet's in-plane capacity sigma_f l_c h: at
  // tan(alpha*) = 1 / (0.68 (rho_w g h / E)^(1/4)), 88.766 deg for these inputs. Beyond, the
  // method does not apply (an input error).
  const double tanStar = 1.0 / (0.68 * std::pow(1025.0 * 9.81 * 0.5 / 5.0e9, 0.25));
  const double alphaStar = std::atan(tanStar) * 180.0 / kPi;
  EXPECT_NEAR(alphaStar, 88.766, 1e-3);
  last = 0.0;
  for (double alpha : {45.0, 60.0, 80.0, 88.0, alphaStar - 1e-2, alphaStar - 1e-4}) {
    in.alphaDeg = alpha;
    const auto c = icedem::croasdaleActions(in);
    EXPECT_GT(c.FH, last) << alpha;
    EXPECT_GT(c.denominator, 0.0) << alpha;
    last = c.FH;
  }
  in.alphaDeg = 45.0;
  EXPECT_GT(last, 1000.0 * icedem::croasdaleActions(in).FH);
  in.alphaDeg = alphaStar + 1e-3;
  EXPECT_THROW(icedem::croasdaleActions(in), ConfigError);
}

TEST(Iso, DownwardConeTakesTheBuoyancyOfTheIcePushedDown) {
  const IsoInputs down = handCase(false);
  IsoInputs up = handCase(true);
  up.rhoI = down.rhoW - down.rhoI; // an upward cone whose ice weighs what the submerged ice lifts
  const auto cd = icedem::croasdaleActions(down), cu = icedem::croasdaleActions(up);
  EXPECT_NEAR(cd.weightDensity, 125.0, 1e-12);
  EXPECT_NEAR(cd.HP, cu.HP, 1e-9 * cu.HP);
  EXPECT_NEAR(cd.HR, cu.HR, 1e-9 * cu.HR);
  EXPECT_NEAR(cd.HL, cu.HL, 1e-9 * cu.HL);
  EXPECT_NEAR(cd.HT, cu.HT, 1e-9 * cu.HT);
  EXPECT_NEAR(cd.HB, icedem::croasdaleActions(handCase(true)).HB, 1e-9 * cd.HB);
  const auto rd = icedem::ralstonActions(down), ru = icedem::ralstonActions(handCase(true));
  EXPECT_NEAR(rd.weightDensity, 125.0, 1e-12);
  EXPECT_NEAR(ru.weightDensity, 1025.0, 1e-12);
  EXPECT_NEAR(rd.FHRideUp, ru.FHRideUp * 125.0 / 1025.0, 1e-9 * ru.FHRideUp);
  EXPECT_NEAR(rd.FHBreaking, ru.FHBreaking, 1e-9 * ru.FHBreaking);
  EXPECT_NEAR(rd.FV - rd.B1 * rd.FH, (ru.FV - ru.B1 * ru.FH) * 125.0 / 1025.0, 1e-6 * std::fabs(rd.FV));
}

TEST(Iso, InputsOutsideTheFormulasAreRefused) {
  auto refused = [](auto change) {
    IsoInputs in = handCase(true);
    change(in);
    EXPECT_THROW(icedem::croasdaleActions(in), ConfigError);
    EXPECT_THROW(icedem::ralstonActions(in), ConfigError);
  };
  refused([](IsoInputs &in) { in.alphaDeg = 0.0; });
  refused([](IsoInputs &in) { in.alphaDeg = 90.0; });
  refused([](IsoInputs &in) { in.alphaDeg = 120.0; });
  refused([](IsoInputs &in) { in.alphaDeg = NAN; });
  refused([](IsoInputs &in) { in.h = 0.0; });
  refused([](IsoInputs &in) { in.h = -0.1; });
  refused([](IsoInputs &in) { in.sigmaF = 0.0; });
  refused([](IsoInputs &in) { in.E = 0.0; });
  refused([](IsoInputs &in) { in.D = 0.0; });
  refused([](IsoInputs &in) { in.DT = in.D; });
  refused([](IsoInputs &in) { in.rhoI = in.rhoW; });
  refused([](IsoInputs &in) { in.mu = -0.1; });
  refused([](IsoInputs &in) { in.mu = 1.0 / std::tan(50.0 * kPi / 180.0); }); // the face locks the ice
  refused([](IsoInputs &in) { in.mu = std::tan(50.0 * kPi / 180.0); });       // the top holds the blocks
  refused([](IsoInputs &in) { in.rubbleAngleDeg = 50.0; });                   // theta must be below alpha
  refused([](IsoInputs &in) { in.porosity = 1.0; });
  try {
    IsoInputs in = handCase(true);
    in.alphaDeg = 95.0;
    icedem::croasdaleActions(in);
  } catch (const ConfigError &e) {
    EXPECT_NE(std::string(e.what()).find("alpha"), std::string::npos) << e.what();
  }
}

// The lattice factors in closed form (the floating-plate tests check the same lattices break
// at them): one square layer 3 pi lambda^3 / 16, one hexagonal sqrt(3) times that, two square
// layers 15 pi / 64, two hexagonal 27 sqrt(3) pi / 128.
TEST(Iso, LatticeFlexuralFactorsOfOneAndTwoLayers) {
  EXPECT_NEAR(icedem::latticeFlexuralFactor("cubic", 1, 1.0, 0.5), 3.0 * kPi / 16.0, 1e-14);
  EXPECT_NEAR(icedem::latticeFlexuralFactor("cubic", 1, 0.8, 0.5), 3.0 * kPi * 0.512 / 16.0, 1e-14);
  EXPECT_NEAR(icedem::latticeFlexuralFactor("hex", 1, 1.0, 0.5), std::sqrt(3.0) * 3.0 * kPi / 16.0, 1e-14);
  EXPECT_NEAR(icedem::latticeFlexuralFactor("cubic", 2, 1.0, 0.5), 15.0 * kPi / 64.0, 1e-14);
  EXPECT_NEAR(icedem::latticeFlexuralFactor("hex", 2, 1.0, 0.5), 27.0 * std::sqrt(3.0) * kPi / 128.0, 1e-14);
  // n square layers: D = kn a^2 n (n^2 - 1) / 12 + n k_b and z_out + R = n a / 2 give
  // pi (4 n^2 - 1) / (16 n^2), which tends to the continuum's A / a^2 = pi / 4 (the regular
  // bending beam's 0.75-0.79)
  for (int n : {3, 4, 8})
    EXPECT_NEAR(icedem::latticeFlexuralFactor("cubic", n, 1.0, 0.5), kPi * (4.0 * n * n - 1.0) / (16.0 * n * n), 1e-14);
}

TEST(Iso, CaseInputsComeFromTheCase) {
  const auto c = icedem::loadCase(icedem::test::sourceDir() + "/cases/bohai/upward.toml", {});
  const auto ic = icedem::isoCaseInputs(c);
  EXPECT_TRUE(ic.in.upward);
  EXPECT_DOUBLE_EQ(ic.in.h, 0.2);
  EXPECT_DOUBLE_EQ(ic.in.alphaDeg, 60.0);
  EXPECT_DOUBLE_EQ(ic.in.D, 3.2);
  EXPECT_DOUBLE_EQ(ic.in.rhoW, 1025.0);
  EXPECT_DOUBLE_EQ(ic.in.mu, 0.1);
  // the brine-reduced bond strength (S 6 ppt, T -10 C) times the square lattice's 3 pi / 16
  const double vb = 6.0 * (0.532 + 49.185 / 10.0) / 1000.0;
  EXPECT_NEAR(ic.in.sigmaF, 0.5e6 * std::exp(-4.29 * std::sqrt(vb)) * 3.0 * kPi / 16.0, 1e-6);
  EXPECT_NEAR(ic.in.E, 4.0 * 1.6e9 / (kPi * 0.2), 1e-3);
  // the face from the 3.2 m waterline to the 1.0 m pile: 1.1 tan(60 deg) high
  EXPECT_NEAR(ic.faceHeight, 1.1 * std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(ic.in.DT, 1.0, 1e-12);
  EXPECT_NEAR(ic.in.rubbleHeight, ic.faceHeight, 1e-12);
  EXPECT_DOUBLE_EQ(ic.in.rideUpThickness, 0.2);
  icedem::JsonObject j;
  icedem::addIsoActions(j, c);
  const std::string s = j.str();
  for (const char *key : {"iso_croasdale_FH_N", "iso_croasdale_FV_N", "iso_ralston_FH_N", "iso_ralston_FV_N"}) {
    const double v = icedem::test::jsonNumber(s, key);
    EXPECT_TRUE(std::isfinite(v) && v > 0.0) << key << " " << v;
  }
  const auto d = icedem::loadCase(icedem::test::sourceDir() + "/cases/bohai/downward.toml", {});
  const auto id = icedem::isoCaseInputs(d);
  EXPECT_FALSE(id.in.upward);
  EXPECT_DOUBLE_EQ(id.in.alphaDeg, 45.0);
  EXPECT_NEAR(id.faceHeight, 1.1, 1e-12);
}

namespace {

struct CliOutcome {
  int status = -1;
  std::string out, err;
};

CliOutcome runIso(const std::string &args) {
  const fs::path dir = fs::temp_directory_path() / ("icedem_iso_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cmd = icedem::test::icedemBinary() + " iso " + args + " > " + (dir / "out.txt").string() + " 2> " +
                          (dir / "err.txt").string();
  const int raw = std::system(cmd.c_str());
  CliOutcome o;
  o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  o.out = icedem::test::readFile(dir / "out.txt");
  o.err = icedem::test::readFile(dir / "err.txt");
  fs::remove_all(dir);
  return o;
}

std::vector<double> allNumbers(const std::string &json, const std::string &key) {
  const std::regex re("\"" + key + "\": ([-+0-9.eE]+|null)");
  std::vector<double> v;
  for (auto it = std::sregex_iterator(json.begin(), json.end(), re); it != std::sregex_iterator(); ++it)
    v.push_back((*it)[1] == "null" ? NAN : std::stod((*it)[1]));
  return v;
}

} // namespace

TEST(Iso, CliGivesBothMethodsForTheHsvaCone) {
  const auto o = runIso(icedem::test::sourceDir() + "/cases/hsva/cone_v380.toml --json");
  ASSERT_EQ(o.status, 0) << o.err;
  for (const char *key : {"FH_N", "FV_N"}) {
    const auto v = allNumbers(o.out, key);
    ASSERT_EQ(v.size(), 2u) << key << "\n" << o.out; // Croasdale, Ralston
    for (double x : v)
      EXPECT_TRUE(std::isfinite(x) && x > 0.0) << key << " " << x;
  }
  EXPECT_NE(o.out.find("\"croasdale\""), std::string::npos);
  EXPECT_NE(o.out.find("\"ralston\""), std::string::npos);
  const auto table = runIso(icedem::test::sourceDir() + "/cases/hsva/cone_v380.toml --rubble-height 0.1");
  EXPECT_EQ(table.status, 0) << table.err;
  EXPECT_NE(table.out.find("H_T turning blocks at the top"), std::string::npos) << table.out;
}

TEST(Iso, CliRefusesACaseWithoutACone) {
  const auto none = runIso(icedem::test::sourceDir() + "/cases/bending/beam.toml");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("no [structure]"), std::string::npos) << none.err;
  const auto cylinder =
      runIso(icedem::test::sourceDir() + "/cases/hsva/cone_v380.toml --set structure.shape=\"cylinder\"");
  EXPECT_EQ(cylinder.status, 2);
  EXPECT_NE(cylinder.err.find("upward_cone"), std::string::npos) << cylinder.err;
  const auto steep = runIso(icedem::test::sourceDir() + "/cases/hsva/cone_v380.toml --set structure.upward_angle=90");
  EXPECT_EQ(steep.status, 2) << steep.out;
}
