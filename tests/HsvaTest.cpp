// Short regression run of the HSVA cone case (a reduced sheet): the ice load on the cone is
// bounded, non-zero and points along +x (the cone is towed along -x into the ice).
#include "CliRun.hpp"

#include <cstdio>
#include <cstdlib>

namespace fs = std::filesystem;
using namespace icedem::test;

// A 0.6 m x 0.8 m sheet of the HSVA ice against the 0.6 m cone at 0.38 m/s for 0.08 s (30 mm
// of travel into the ice). Bound: the load cannot exceed the force that breaks every bond across
// the contact width in tension, n sigma_b pi r^2 with n = 0.6 m / 32 mm = 19 bonds: 7.5 kN.
TEST(HsvaRegression, ShortRunLoadsTheConeAlongPlusX) {
  const fs::path out = fs::temp_directory_path() / ("icedem_hsva_" + std::to_string(::getpid()));
  fs::remove_all(out);
  ASSERT_TRUE(runQuiet(sourceDir() + "/cases/hsva/cone_v380.toml --set plate.length=0.6 --set plate.width=0.8"
                                     " --set structure.position=[0.922,0.4,0.0] --set run.end_time=0.08",
                       out));
  const std::string s = readFile(out / "summary.json");
  const double F0 = jsonNumber(s, "F0_N"), mean = jsonNumber(s, "mean_N"), F0z = jsonNumber(s, "F0_N_z");
  std::printf("hsva short run: F0 %.1f N, mean %.1f N, F0_z %.1f N, bonds %g of %g\n", F0, mean, F0z,
              jsonNumber(s, "bonds_intact"), jsonNumber(s, "bonds_initial"));
  const double bound = 19 * 0.5e6 * M_PI * 0.016 * 0.016;
  EXPECT_GT(F0, 1.0);
  EXPECT_LT(F0, bound);
  EXPECT_GT(mean, 0.0);
  EXPECT_EQ(jsonNumber(s, "load_sign"), 1.0);    // along +x, the ice drift relative to the cone
  EXPECT_EQ(jsonNumber(s, "load_sign_z"), -1.0); // the ice riding up the cone pushes it down
  EXPECT_GT(F0z, 1.0);
  EXPECT_LT(F0z, F0); // a 61.4 deg cone: mostly horizontal load
  EXPECT_TRUE(fs::exists(out / "loads.h5"));
  // The breaking cycles are counted on the load averaged over D / v = 32 mm / 0.38 m/s = 84 ms,
  // to the nearest odd number of 1 ms records; `icedem analyze` recomputes every statistic of
  // the summary from loads.h5 (written in full precision) and the resolved case beside it.
  EXPECT_EQ(jsonNumber(s, "ice_speed_m_per_s"), 0.38);
  EXPECT_NEAR(jsonNumber(s, "analysis_smoothing_s"), 0.032 / 0.38, 1.1e-3);
  const std::string cmd = icedemBinary() + " analyze " + (out / "loads.h5").string() + " > " +
                          (out / "analysis.json").string() + " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string a = readFile(out / "analysis.json");
  for (const char *key : {"F0_N", "Fb_N", "Fc_N", "mean_N", "std_N", "frequency_Hz", "breaking_peaks",
                          "analysis_smoothing_s", "F0_N_z", "Fb_N_z", "ice_speed_m_per_s"})
    EXPECT_NEAR(jsonNumber(a, key), jsonNumber(s, key), 1e-9 * std::abs(jsonNumber(s, key))) << key;
  fs::remove_all(out);
}

// Two cases run as one batch (side by side in one engine) give each the same result as its own
// run: the scenes never touch, and every particle's gather runs over the same partners in the
// same order. Asserted to 1e-9 relative (the engine repeats bit for bit; the margin only allows
// for a different order of the cell grid).
TEST(Batch, EachCaseAsInItsOwnRun) {
  const fs::path out = fs::temp_directory_path() / ("icedem_batch_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string shrink = " --set plate.length=0.6 --set plate.width=0.8"
                             " --set structure.position=[0.922,0.4,0.0] --set run.end_time=0.06";
  const std::string a = sourceDir() + "/cases/hsva/cone_v380.toml", b = sourceDir() + "/cases/hsva/cone_v100.toml";
  ASSERT_TRUE(runQuiet(a + shrink, out / "single"));
  ASSERT_TRUE(runQuiet(a + " " + b + shrink, out / "batch"));
  const std::string single = readFile(out / "single" / "summary.json");
  const std::string batched = readFile(out / "batch" / "cone_v380" / "summary.json");
  const std::string other = readFile(out / "batch" / "cone_v100" / "summary.json");
  for (const char *key : {"F0_N", "mean_N", "F0_N_z", "std_N", "bonds_intact", "particles", "steps"}) {
    const double x = jsonNumber(single, key), y = jsonNumber(batched, key);
    EXPECT_NEAR(y, x, 1e-9 * std::abs(x)) << key;
  }
  std::printf("batch: F0 %.3f N alone, %.3f N in the batch; the other case (0.1 m/s) %.3f N\n",
              jsonNumber(single, "F0_N"), jsonNumber(batched, "F0_N"), jsonNumber(other, "F0_N"));
  EXPECT_EQ(jsonNumber(other, "particles"), jsonNumber(single, "particles"));
  EXPECT_NE(jsonNumber(other, "F0_N"), jsonNumber(single, "F0_N")); // its own speed
  EXPECT_TRUE(fs::exists(out / "batch" / "cone_v100" / "loads.h5"));
  EXPECT_TRUE(fs::exists(out / "batch" / "cone_v100" / "snapshots.xdmf"));
  fs::remove_all(out);
}
