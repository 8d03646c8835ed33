// `icedem sweep`: the variants it makes, the batches it runs them in, its table, and that a
// variant run in the sweep's batch gives the loads it gives alone.
#include "../kernels/Types.hpp"
#include "../src/config/CaseConfig.hpp"
#include "../src/io/Json.hpp"
#include "../src/io/TextFile.hpp"
#include "../src/run/Sweep.hpp"
#include "CliRun.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

using namespace icedem;
namespace fs = std::filesystem;

TEST(Sweep, ValuesSplitAtTopLevelCommasOnly) {
  const SweepAxis a = parseSweepAxis("structure.velocity=[-0.1, 0.0, 0.0],[-0.38,0,0]");
  EXPECT_EQ(a.key, "structure.velocity");
  ASSERT_EQ(a.values.size(), 2u);
  EXPECT_EQ(a.values[0], "[-0.1, 0.0, 0.0]");
  EXPECT_EQ(a.values[1], "[-0.38,0,0]");
  EXPECT_EQ(expandSweep({a})[0].name, "00_velocity--0.1_0.0_0.0");
  const SweepAxis s = parseSweepAxis("contact.model=\"hertz\", \"lin,ear\"");
  ASSERT_EQ(s.values.size(), 2u);
  EXPECT_EQ(s.values[1], "\"lin,ear\"");
  EXPECT_THROW(parseSweepAxis("structure.upward_angle"), ConfigError);
  EXPECT_THROW(parseSweepAxis("=45,55"), ConfigError);
  EXPECT_THROW(parseSweepAxis("structure.upward_angle=45,,55"), ConfigError);
  EXPECT_THROW(parseSweepAxis("structure.upward_angle=45,"), ConfigError);
  EXPECT_THROW(parseSweepAxis("structure.velocity=[-0.1,0,0"), ConfigError);
}

TEST(Sweep, EveryCombinationOnceTheLastAxisFastest) {
  const std::vector<SweepAxis> axes = {parseSweepAxis("structure.upward_angle=45,55,70"),
                                       parseSweepAxis("ice.diameter=0.032,0.04")};
  const auto v = expandSweep(axes);
  ASSERT_EQ(v.size(), 6u);
  EXPECT_EQ(v[0].name, "00_upward_angle-45_diameter-0.032");
  EXPECT_EQ(v[1].name, "01_upward_angle-45_diameter-0.04");
  EXPECT_EQ(v[5].name, "05_upward_angle-70_diameter-0.04");
  EXPECT_EQ(v[3].sets, (std::vector<std::string>{"structure.upward_angle=55", "ice.diameter=0.04"}));
  EXPECT_EQ(v[4].values, (std::vector<std::string>{"70", "0.032"}));
  EXPECT_THROW(expandSweep({}), ConfigError);
  EXPECT_THROW(expandSweep({axes[0], axes[0]}), ConfigError);
  const SweepAxis many = parseSweepAxis("run.end_time=1,2,3,4,5,6,7,8,9");
  EXPECT_THROW(expandSweep({many, parseSweepAxis("ice.kn=1,2,3,4,5,6,7,8")}), ConfigError); // 72 variants
}

TEST(Sweep, SummaryScalarsReadBackAsWritten) {
  JsonObject nested;
  nested.add("inner_N", 3.0);
  JsonObject j;
  j.add("status", "completed")
      .add("F0_N", 512.25)
      .add("walls", nested)
      .add("breaking_peaks", 7)
      .add("lengths", std::vector<double>{1.0, 2.0});
  const fs::path dir = fs::temp_directory_path() / "icedem_sweep_json";
  fs::create_directories(dir);
  writeTextAtomically((dir / "summary.json").string(), j.str() + "\n");
  const auto s = readSummaryScalars(dir / "summary.json");
  EXPECT_EQ(s.at("status"), "\"completed\"");
  EXPECT_DOUBLE_EQ(std::stod(s.at("F0_N")), 512.25);
  EXPECT_EQ(s.at("breaking_peaks"), "7");
  EXPECT_EQ(s.count("walls"), 0u);
  EXPECT_EQ(s.count("inner_N"), 0u);
  EXPECT_EQ(s.count("lengths"), 0u);
  EXPECT_TRUE(readSummaryScalars(dir / "missing.json").empty());
}

namespace {

struct Outcome {
  int status = -1;
  std::string out, err;
};

Outcome sweepCli(const std::string &args) {
  const fs::path dir = fs::temp_directory_path();
  const std::string o = (dir / "icedem_sweep_stdout.txt").string(), e = (dir / "icedem_sweep_stderr.txt").string();
  const std::string cmd = icedem::test::icedemBinary() + " sweep " + args + " > " + o + " 2> " + e;
  const int raw = std::system(cmd.c_str());
  Outcome r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = icedem::test::readFile(o);
  r.err = icedem::test::readFile(e);
  return r;
}

/// A small HSVA sheet: the cone meets it at 0.06 s and breaks its edge by 0.12 s.
std::string smallHsva() {
  return icedem::test::sourceDir() +
         "/cases/hsva/cone_short.toml --set plate.length=0.6 --set plate.width=0.8 --set run.end_time=0.12"
         " --set run.snapshot_interval=0 --set \"structure.position=[0.935, 0.4, 0.0]\"";
}

size_t column(const std::vector<std::string> &header, const std::string &name) {
  for (size_t k = 0; k < header.size(); ++k)
    if (header[k] == name)
      return k;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

} // namespace

// Two cone angles share every law: one batch. Each row of sweep.csv is its variant's summary, the
// ISO 19906 action rises with the angle (both methods grow with the cone's steepness), and the
// variant run in the batch gives the loads it gives run alone: the scenes are side by side and
// touch only their own cone.
TEST(Sweep, ConeAnglesRunAsOneBatchWithTheLoadsEachGivesAlone) {
  const fs::path out = fs::temp_directory_path() / "icedem_sweep_angles";
  fs::remove_all(out);
  const auto r = sweepCli(smallHsva() + " --vary structure.upward_angle=55,70 -q --no-chart -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = icedem::test::readCsv(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 3u) << r.out;
  const auto &h = rows[0];
  EXPECT_EQ(h[2], "structure.upward_angle");
  for (size_t k = 1; k < 3; ++k) {
    EXPECT_EQ(rows[k][column(h, "status")], "completed");
    const std::string summary = icedem::test::readFile(out / rows[k][column(h, "folder")] / "summary.json");
    EXPECT_DOUBLE_EQ(std::stod(rows[k][column(h, "F0_N")]), icedem::test::jsonNumber(summary, "F0_N"));
    EXPECT_GT(std::stod(rows[k][column(h, "F0_N")]), 0.0);
  }
  EXPECT_FALSE(fs::exists(out / "batch1")) << "one batch: the variants' folders are in the sweep folder";
  for (const char *iso : {"iso_croasdale_FH_N", "iso_ralston_FH_N"})
    EXPECT_GT(std::stod(rows[2][column(h, iso)]), std::stod(rows[1][column(h, iso)])) << iso;
  const fs::path alone = fs::temp_directory_path() / "icedem_sweep_alone70";
  fs::remove_all(alone);
  ASSERT_TRUE(icedem::test::runQuiet(smallHsva() + " --set structure.upward_angle=70", alone));
  const std::string a = icedem::test::readFile(alone / "summary.json");
  const std::string b = icedem::test::readFile(out / rows[2][column(h, "folder")] / "summary.json");
  // The batch and the lone run differ by round-off only: in FP64 on a CPU the y components of the
  // load (1e-10 N against 1e3 N along x, opposite signs) and never the x statistics' printed
  // digits. On a GPU that round-off reaches the last printed digit of the x mean: measured
  // 148.266844316 against 148.266844317 N on an H200 (7e-12 relative), within 1e-9.
  // With the incremental state stored in FP32 such a round-off difference can move a stored value
  // by one FP32 step (6e-8 relative): measured 1.3e-8 relative in F0, well within 1e-6.
  const bool fp32 = sizeof(icedem::StateReal) == 4;
  const bool device = icedem::kDeviceMemory;
  for (const char *key : {"F0_N", "Fb_N", "mean_N", "Fx_step_max_N", "bonds_intact"}) {
    const double x = icedem::test::jsonNumber(a, key), y = icedem::test::jsonNumber(b, key);
    if (fp32)
      EXPECT_NEAR(y, x, 1e-6 * std::abs(x)) << key;
    else if (device)
      EXPECT_NEAR(y, x, 1e-9 * std::abs(x)) << key;
    else
      EXPECT_DOUBLE_EQ(x, y) << key;
  }
}

// Two bond strengths differ in a law: two batches, each in its own folder. The same command
// again keeps the finished batches (nothing rerun), and the weaker ice carries less load.
TEST(Sweep, VariantsOfOtherLawsRunAsBatchesOfTheirOwnAndASweepGoesOn) {
  const fs::path out = fs::temp_directory_path() / "icedem_sweep_strength";
  fs::remove_all(out);
  const std::string args = smallHsva() + " --vary bond.sigma_b_max=0.1e6,0.5e6 -q --no-chart -o " + out.string();
  const auto r = sweepCli(args);
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(fs::exists(out / "batch1" / "00_sigma_b_max-0.1e6" / "summary.json"));
  ASSERT_TRUE(fs::exists(out / "batch2" / "01_sigma_b_max-0.5e6" / "summary.json"));
  const auto rows = icedem::test::readCsv(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 3u);
  const auto &h = rows[0];
  const double weak = std::stod(rows[1][column(h, "F0_N")]), strong = std::stod(rows[2][column(h, "F0_N")]);
  // The HSVA load is strength-limited (E3 in docs/validation.md: half the bond strength, a third
  // of F0), so a fifth of the strength must carry well under half the peak load.
  EXPECT_LT(weak, 0.5 * strong);
  const auto stamp = fs::last_write_time(out / "batch1" / "00_sigma_b_max-0.1e6" / "summary.json");
  const auto again = sweepCli(smallHsva() + " --vary bond.sigma_b_max=0.1e6,0.5e6 --no-chart -o " + out.string());
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find("finished already: kept"), std::string::npos) << again.err;
  EXPECT_EQ(fs::last_write_time(out / "batch1" / "00_sigma_b_max-0.1e6" / "summary.json"), stamp);
  // Another sweep into the same folder would take these variants for its own: refused.
  const auto other = sweepCli(
      smallHsva() + " --set ice.density=900 --vary bond.sigma_b_max=0.1e6,0.5e6 -q --no-chart -o " + out.string());
  EXPECT_EQ(other.status, 2) << other.err;
  EXPECT_NE(other.err.find("holds another sweep"), std::string::npos) << other.err;
}

// A sweep stopped by its wall limit keeps its checkpoint; the same command again continues the
// batch from it to the end (a restart repeats the run bit for bit: Restart.*). The limit, counted
// from the process's start, is half a second: a GPU ran the whole sweep in 1.7 s.
TEST(Sweep, AnInterruptedSweepGoesOnFromItsCheckpoint) {
  const fs::path out = fs::temp_directory_path() / "icedem_sweep_interrupted";
  fs::remove_all(out);
  const std::string args =
      smallHsva() + " --vary structure.upward_angle=55,70 --wall-limit 0.5 -q --no-chart -o " + out.string();
  const auto first = sweepCli(args);
  ASSERT_EQ(first.status, 4) << first.err;
  ASSERT_TRUE(fs::exists(out / "checkpoint.h5"));
  const auto stopped = readSummaryScalars(out / "00_upward_angle-55" / "summary.json");
  EXPECT_EQ(stopped.at("status"), "\"interrupted\"");
  const auto again = sweepCli(smallHsva() + " --vary structure.upward_angle=55,70 -q --no-chart -o " + out.string());
  ASSERT_EQ(again.status, 0) << again.err;
  const auto rows = icedem::test::readCsv(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 3u);
  const auto &h = rows[0];
  for (size_t k = 1; k < 3; ++k) {
    EXPECT_EQ(rows[k][column(h, "status")], "completed");
    EXPECT_NEAR(std::stod(rows[k][column(h, "simulated_time_s")]), 0.12, 1e-4);
    EXPECT_GT(std::stod(rows[k][column(h, "F0_N")]), 0.0);
  }
}

TEST(Sweep, BadSweepsAreRefusedBeforeAnythingRuns) {
  const fs::path out = fs::temp_directory_path() / "icedem_sweep_bad";
  fs::remove_all(out);
  for (const std::string &bad : {std::string(" --vary structure.upward_angle"),
                                 std::string(" --vary structure.upward_angle=45 --vary structure.upward_angle=55"),
                                 std::string(" --vary structure.upward_angle=45,55 --set structure.upward_angle=50"),
                                 std::string(" --vary structure.no_such_key=1,2")}) {
    const auto r = sweepCli(smallHsva() + bad + " -q --no-chart -o " + out.string());
    EXPECT_EQ(r.status, 2) << bad << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out / "sweep.csv")) << bad;
  }
  const auto r = sweepCli(smallHsva() + " --vary structure.upward_angle=45,95 -q --no-chart -o " + out.string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("variant 01_upward_angle-95"), std::string::npos) << r.err;
}
