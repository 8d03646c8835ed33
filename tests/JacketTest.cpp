// A jacket's legs: each leg a single mass on its own spring, or the legs of one rigid deck, against
// their analytic responses; and a run in which a ball strikes one leg of four: each leg records
// its own load, the structure their sum, and the struck leg takes the ball's momentum.
#include "CliRun.hpp"
#include "src/structure/StructureModel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace icedem;
namespace fs = std::filesystem;

// Separate legs: each moves exactly as the paper's single mass under its own force.
TEST(Jacket, SeparateLegsMoveAsSingleMasses) {
  const double M = 1000.0, K = 1e7, xi = 0.03, dt = 1e-4;
  const std::vector<double> dx{0.0, 2.0, 0.0}, dy{0.0, 0.0, 2.0};
  StructureModel jacket = StructureModel::legs(dx, dy, "separate", M, xi, K, dt);
  ASSERT_EQ(jacket.legCount(), 3);
  std::vector<StructureModel> single;
  for (int k = 0; k < 3; ++k)
    single.push_back(StructureModel::singleMass(M, xi, K, dt));
  double worst = 0.0, scale = 0.0;
  for (int n = 1; n <= 4000; ++n) {
    Eigen::VectorXd f(9);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d fk(1e3 * std::sin(50.0 * (k + 1) * n * dt), 500.0 * k, 10.0);
      f.segment<3>(3 * k) = fk;
      single[k].step(fk);
    }
    jacket.step(f);
    const Eigen::VectorXd u = jacket.displacement();
    for (int k = 0; k < 3; ++k) {
      const Eigen::VectorXd uk = single[k].displacement();
      for (int q = 0; q < 3; ++q) {
        worst = std::max(worst, std::fabs(u[3 * k + q] - uk[q]));
        scale = std::max(scale, std::fabs(uk[q]));
      }
    }
  }
  EXPECT_GT(scale, 1e-5);
  EXPECT_LE(worst, 1e-12 * scale);
}

// A rigid deck on four legs at (+-a, +-a), each on a spring K: a static force F along x on the
// leg at (a, a) translates the deck by F / 4K and turns it by -F / (8 K a), so the two legs on
// the loaded side (y = +a) move 3F / 8K along x, the other two F / 8K, and along y the legs move
// -+F / 8K; the springs together carry F. Separate legs: the loaded one moves F / K, no other.
TEST(Jacket, DeckSharesOneLegsLoadAsARigidBody) {
  const double M = 1000.0, K = 1e7, xi = 0.7, dt = 1e-4, a = 3.0, F = 2e4;
  const std::vector<double> dx{a, -a, -a, a}, dy{a, a, -a, -a};
  for (const std::string coupling : {"deck", "separate"}) {
    StructureModel s = StructureModel::legs(dx, dy, coupling, M, xi, K, dt);
    Eigen::VectorXd f = Eigen::VectorXd::Zero(12);
    f[0] = F;
    for (int n = 0; n < 20000; ++n) // 2 s: the modes (5 Hz) have decayed by e^-44
      s.step(f);
    const Eigen::VectorXd u = s.displacement();
    const double tol = 1e-9 * F / K;
    if (coupling == "deck") {
      const double ux[4] = {3.0 / 8.0, 3.0 / 8.0, 1.0 / 8.0, 1.0 / 8.0},
                   uy[4] = {-1.0 / 8.0, 1.0 / 8.0, 1.0 / 8.0, -1.0 / 8.0};
      for (int k = 0; k < 4; ++k) {
        EXPECT_NEAR(u[3 * k], ux[k] * F / K, tol) << "leg " << k + 1;
        EXPECT_NEAR(u[3 * k + 1], uy[k] * F / K, tol) << "leg " << k + 1;
        EXPECT_EQ(u[3 * k + 2], 0.0);
      }
    } else {
      EXPECT_NEAR(u[0], F / K, tol);
      for (int q = 1; q < 12; ++q)
        EXPECT_EQ(u[q], 0.0) << "component " << q;
    }
    EXPECT_NEAR(s.supportForce()[0], F, 1e-6 * F) << coupling;
    EXPECT_NEAR(s.supportForce()[1], 0.0, 1e-6 * F) << coupling;
  }
}

namespace {

fs::path scratch() {
  static const fs::path dir = fs::temp_directory_path() / ("icedem_jacket_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

/// loads.csv as columns by name.
std::map<std::string, std::vector<double>> readLoads(const fs::path &csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string cell; std::getline(header, cell, ',');)
    names.push_back(cell);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    size_t k = 0;
    for (std::string cell; std::getline(row, cell, ','); ++k)
      cols[names.at(k)].push_back(std::stod(cell));
  }
  return cols;
}

// Four cylinder legs 1 m apart on fixed ground, no gravity, no water; a steel ball of 0.1 m at
// 1 m/s along x, in line with leg 1 only, 5 cm from it.
const char *kJacket = R"(title = "ball against one leg of four"
[run]
end_time = 0.12
gravity = [0.0, 0.0, 0.0]
[ice]
density = 920.0
diameter = 0.1
kn = 2.6e7
[structure]
shape = "cylinder"
waterline_diameter = 0.4
top = 0.5
bottom = -0.5
position = [0.0, 0.0, 0.0]
leg_x = [-0.5, 0.5, -0.5, 0.5]
leg_y = [0.5, 0.5, -0.5, -0.5]
motion = "fixed"
mass = 100.0
damping_ratio = 0.03
stiffness = 1.0e6
[[sphere]]
radius = 0.05
density = 7850.0
position = [-0.8, 0.5, 0.0]
velocity = [1.0, 0.0, 0.0]
)";

} // namespace

// The ball strikes leg 1: that leg's columns carry the whole load and its impulse is the ball's
// change of momentum; the structure's columns are the sum of the legs'; the other legs stay at
// rest on their own springs (separate) and move with the deck (deck); summary.json has each
// leg's statistics, the struck leg's F0 the structure's.
TEST(Jacket, EachLegRecordsItsOwnLoadAndTheStructureTheirSum) {
  const fs::path toml = scratch() / "jacket.toml";
  std::ofstream(toml) << kJacket;
  for (const std::string coupling : {"separate", "deck"}) {
    const fs::path out = scratch() / ("run_" + coupling);
    fs::remove_all(out);
    ASSERT_TRUE(icedem::test::runQuiet(toml.string() + " --set structure.coupling=\"" + coupling + "\"", out))
        << coupling;
    auto cols = readLoads(out / "loads.csv");
    const auto &t = cols["time_s"];
    ASSERT_GT(t.size(), 100u);
    double impulse = 0.0, peak = 0.0;
    bool othersMove = false;
    for (size_t r = 0; r < t.size(); ++r) {
      for (const char *q : {"Fx", "Fy", "Fz"}) {
        double sum = 0.0;
        for (int k = 1; k <= 4; ++k)
          sum += cols["leg" + std::to_string(k) + "_" + q + "_N"][r];
        EXPECT_NEAR(cols[std::string("structure_") + q + "_N"][r], sum, 1e-12 * (1.0 + std::fabs(sum)));
      }
      for (int k = 2; k <= 4; ++k) {
        EXPECT_EQ(cols["leg" + std::to_string(k) + "_Fx_N"][r], 0.0) << "leg " << k << " record " << r;
        othersMove = othersMove || cols["leg" + std::to_string(k) + "_ux_m"][r] != 0.0;
      }
      // The records are 1 ms means: their sum times 1 ms is the impulse on the leg.
      impulse += cols["leg1_Fx_N"][r] * (r == 0 ? t[0] : t[r] - t[r - 1]);
      peak = std::max(peak, cols["leg1_Fx_N"][r]);
    }
    const double mass = 7850.0 * 4.0 / 3.0 * M_PI * std::pow(0.05, 3);
    const double v0 = 1.0, v1 = cols["sphere0_vx_m_per_s"].back();
    EXPECT_LT(v1, 0.0) << "the ball rebounds";
    EXPECT_GT(peak, 100.0);
    // The leg's push on the ball is the ball's change of momentum (gravity and water off).
    EXPECT_NEAR(-impulse, mass * (v1 - v0), 0.01 * mass * v0) << coupling;
    EXPECT_EQ(othersMove, coupling == "deck") << coupling;
    const std::string json = icedem::test::readFile(out / "summary.json");
    EXPECT_NE(json.find("\"legs_coupling\": \"" + coupling + "\""), std::string::npos);
    const size_t leg1 = json.find("\"leg1\": {"), leg2 = json.find("\"leg2\": {");
    ASSERT_NE(leg1, std::string::npos);
    ASSERT_NE(leg2, std::string::npos);
    EXPECT_DOUBLE_EQ(icedem::test::jsonNumber(json.substr(leg1), "F0_N"), icedem::test::jsonNumber(json, "F0_N"));
    EXPECT_GT(icedem::test::jsonNumber(json, "F0_N"), 100.0);
    EXPECT_EQ(icedem::test::jsonNumber(json.substr(leg2), "F0_N"), 0.0);
  }
}

// Legs that would touch, and unmatched offsets, are bad input (status 2).
TEST(Jacket, TouchingLegsAndUnmatchedOffsetsAreRefused) {
  const fs::path toml = scratch() / "jacket_bad.toml";
  std::ofstream(toml) << kJacket;
  const fs::path out = scratch() / "run_bad";
  for (const std::string set : {"--set structure.leg_x=[-0.5,-0.2,-0.5,0.5]", "--set structure.leg_y=[0.5,0.5,-0.5]",
                                "--set structure.leg_x=[0.0] --set structure.leg_y=[0.0]"}) {
    const std::string cmd = icedem::test::icedemBinary() + " run " + toml.string() + " " + set + " -q -o " +
                            out.string() + " > /dev/null 2>&1";
    const int raw = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 2) << set;
  }
}

// A jacket restarts as it ran: split during the ball's impact at a record (step 1000 of dt
// 5.08e-5 s; deck coupling), the records and
// each leg's statistics are those of the run in one piece.
TEST(Jacket, SplitRunRecordsAsTheWholeOne) {
  const fs::path toml = scratch() / "jacket_restart.toml";
  std::ofstream(toml) << kJacket;
  const std::string args = toml.string() + " --set structure.coupling=\"deck\"";
  const fs::path whole = scratch() / "restart_whole", split = scratch() / "restart_split";
  fs::remove_all(whole);
  fs::remove_all(split);
  ASSERT_TRUE(icedem::test::runQuiet(args, whole));
  ASSERT_TRUE(icedem::test::runQuiet(args + " --set run.end_time=0.0508", split));
  const std::string cmd = icedem::test::icedemBinary() + " run --restart " + split.string() +
                          " --set run.end_time=0.12 -q > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(icedem::test::readFile(split / "loads.csv"), icedem::test::readFile(whole / "loads.csv"));
  const std::string a = icedem::test::readFile(whole / "summary.json"),
                    b = icedem::test::readFile(split / "summary.json");
  for (const std::string leg : {"\"leg1\": {", "\"leg2\": {"})
    for (const char *key : {"F0_N", "mean_N", "Fx_step_max_N", "F0_N_z"})
      EXPECT_EQ(icedem::test::jsonNumber(b.substr(b.find(leg)), key),
                icedem::test::jsonNumber(a.substr(a.find(leg)), key))
          << leg << " " << key;
  EXPECT_EQ(icedem::test::jsonNumber(b, "F0_N"), icedem::test::jsonNumber(a, "F0_N"));
}
