// Short regression run of the HSVA cone case (a reduced sheet): the ice load on the cone is
// bounded, non-zero and points along +x (the cone is towed along -x into the ice).
#include "CliRun.hpp"

#include <cstdio>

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
  fs::remove_all(out);
}
