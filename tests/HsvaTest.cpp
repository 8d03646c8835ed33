// Short regression run of the HSVA cone case (a reduced sheet): the ice load on the cone is
// bounded, non-zero and points along +x (the cone is towed along -x into the ice).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {
std::string envOr(const char *name, const char *fallback) {
  const char *v = std::getenv(name);
  return v && *v ? v : fallback;
}
double jsonNumber(const std::string &json, const std::string &key) {
  const std::regex re("\"" + key + "\": ([-+0-9.eE]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re))
    ADD_FAILURE() << "no " << key << " in summary";
  return m.empty() ? NAN : std::stod(m[1]);
}
} // namespace

// A 0.6 m x 0.8 m sheet of the HSVA ice against the 0.6 m cone at 0.38 m/s for 0.08 s (30 mm
// of travel into the ice). Bound: the load cannot exceed the force that breaks every bond across
// the contact width in tension, n sigma_b pi r^2 with n = 0.6 m / 32 mm = 19 bonds: 7.5 kN.
TEST(HsvaRegression, ShortRunLoadsTheConeAlongPlusX) {
  const fs::path out = fs::temp_directory_path() / ("icedem_hsva_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string cmd = envOr("ICEDEM_BINARY", ICEDEM_BINARY) + std::string(" run ") +
                          envOr("ICEDEM_SOURCE_DIR", ICEDEM_SOURCE_DIR) + "/cases/hsva/cone_v380.toml -q -o " +
                          out.string() +
                          " --set plate.length=0.6 --set plate.width=0.8 --set structure.position=[0.922,0.4,0.0]"
                          " --set run.end_time=0.08 > /dev/null 2>&1";
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << cmd;
  std::ifstream in(out / "summary.json");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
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
