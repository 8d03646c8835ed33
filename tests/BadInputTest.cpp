// Each class of bad input: exit status 2, a message naming key, value, what is allowed and the
// position, and nothing written.
#include "CliRun.hpp"
#include "kernels/Types.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int status = -1;
  std::string err;
};

fs::path scratch() {
  static const fs::path dir = fs::temp_directory_path() / ("icedem_badinput_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

Outcome runIcedem(const std::string &args) {
  const fs::path errFile = scratch() / "stderr.txt";
  const std::string cmd = icedem::test::icedemBinary() + " run " + args + " -q > /dev/null 2> " + errFile.string();
  const int raw = std::system(cmd.c_str());
  Outcome o;
  o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(errFile);
  std::stringstream ss;
  ss << in.rdbuf();
  o.err = ss.str();
  return o;
}

fs::path writeCase(const std::string &name, const std::string &text) {
  const fs::path p = scratch() / name;
  std::ofstream(p) << text;
  return p;
}

const char *kValid = R"(title = "bad input base"
[run]
end_time = 0.001
[ice]
density = 920.0
diameter = 0.032
kn = 2.6e7
[plate]
length = 0.2
width = 0.2
)";

void expectRejected(const std::string &args, const std::vector<std::string> &needles) {
  const fs::path out = scratch() / "out";
  fs::remove_all(out);
  const Outcome o = runIcedem(args + " -o " + out.string());
  EXPECT_EQ(o.status, 2) << args << "\n" << o.err;
  for (const auto &n : needles)
    EXPECT_NE(o.err.find(n), std::string::npos) << "missing '" << n << "' in: " << o.err;
  EXPECT_FALSE(fs::exists(out)) << "output written for rejected input " << args;
}

} // namespace

TEST(BadInput, ValidBaseCaseRuns) {
  const fs::path out = scratch() / "ok";
  fs::remove_all(out);
  const Outcome o = runIcedem(writeCase("valid.toml", kValid).string() + " -o " + out.string());
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "case.resolved.toml"));
}

TEST(BadInput, UnknownKey) {
  const auto p = writeCase("unknown.toml", std::string(kValid) + "[contact]\nmu_ppp = 0.2\n");
  expectRejected(p.string(), {"contact.mu_ppp", "unknown key", "mu_pp", "unknown.toml:12:"});
}

TEST(BadInput, WrongType) {
  const auto p = writeCase("type.toml", std::string(kValid) + "[contact]\ne_pp = \"bouncy\"\n");
  expectRejected(p.string(), {"contact.e_pp", "\"bouncy\"", "expected a number", "type.toml:12:"});
}

TEST(BadInput, ValueOutOfRange) {
  const auto p = writeCase("range.toml", std::string(kValid) + "[contact]\ne_pp = 1.5\n");
  expectRejected(p.string(), {"contact.e_pp = 1.5", "out of range", "(0, 1]", "range.toml:12:"});
}

TEST(BadInput, TemperatureAtOrAboveZero) {
  const auto p = writeCase("temp.toml", std::string(kValid) + "[bond]\nsalinity = 6.0\ntemperature = 0.0\n");
  expectRejected(p.string(), {"bond.temperature = 0.0", "out of range", "temp.toml:13:"});
}

TEST(BadInput, MissingFile) {
  expectRejected((scratch() / "no_such_case.toml").string(), {"no_such_case.toml", "not found"});
}

TEST(BadInput, TomlSyntaxError) {
  const auto p = writeCase("syntax.toml", std::string(kValid) + "[contact\nmu_pp = 0.2\n");
  expectRejected(p.string(), {"syntax.toml:11:", "syntax error"});
}

TEST(BadInput, SetOverrideChecked) {
  const auto p = writeCase("valid.toml", kValid);
  expectRejected(p.string() + " --set contact.e_pp=2", {"contact.e_pp = 2", "--set", "out of range"});
  expectRejected(p.string() + " --set run.no_such=1", {"run.no_such", "unknown key"});
  expectRejected(p.string() + " --set novalue", {"key=value"});
}

TEST(BadInput, TimeStepAboveStableBound) {
  const auto p = writeCase("valid.toml", kValid);
  expectRejected(p.string() + " --set run.dt=1e-3", {"run.dt = 0.001", "exceeds the stable bound", "allowed"});
}

TEST(BadInput, InconsistentStiffness) {
  const auto p = writeCase("valid.toml", kValid);
  expectRejected(p.string() + " --set ice.youngs_modulus=1e7", {"youngs_modulus", "kn", "exactly one"});
}

TEST(BadInput, RandomPlateOfSeveralLayers) {
  const auto p = writeCase("valid.toml", kValid);
  expectRejected(p.string() + " --set plate.packing=\"random\" --set plate.layers=2",
                 {"plate.packing = \"random\"", "one layer", "plate.layers = 2", "allowed: 1"});
}

// A batch runs cases side by side in one engine: they must share every law, and hold no wall
// that reaches across (a plane or cylinder).
TEST(BadInput, BatchOfDifferentPhysics) {
  const auto a = writeCase("valid.toml", kValid);
  const auto b = writeCase("other_mu.toml", std::string(kValid) + "[contact]\nmu_pp = 0.3\n");
  expectRejected(a.string() + " " + b.string(), {"other_mu.toml", "batch", "same ice, contact"});
}

TEST(BadInput, BatchWithAPlaneWall) {
  const auto a = writeCase("valid.toml", kValid);
  const auto b = writeCase("floor.toml", std::string(kValid) + "[[wall]]\nname = \"floor\"\ntype = \"plane\"\n"
                                                               "point = [0.0, 0.0, -0.1]\naxis = [0.0, 0.0, 1.0]\n");
  expectRejected(a.string() + " " + b.string(), {"floor.toml", "wall 'floor'", "batch"});
}

// One engine holds at most 16 walls (kMaxWalls): four jackets of four legs run as one batch, a
// fifth is refused before anything runs, with the count and the remedy.
TEST(BadInput, BatchOfMoreWallsThanTheEngineHolds) {
  std::string five;
  for (const char *c : {"2D_0deg", "2D_45deg", "4D_0deg", "4D_45deg", "8D_0deg"})
    five += icedem::test::sourceDir() + "/cases/bohai/jacket4_" + c + ".toml ";
  expectRejected(five, {"20 walls", "at most 16", "fewer cases in one batch"});
}

// Two heavily overlapping spheres fly apart far faster than run.max_speed: the run stops with
// status 3, names the step and the cause, and keeps what it wrote (summary and loads).
TEST(UnstableRun, StopsNamingStepAndCause) {
  const auto p = writeCase("unstable.toml", R"(title = "overlapping spheres"
[run]
end_time = 0.01
max_speed = 5.0
[ice]
kn = 2.6e7
[[sphere]]
radius = 0.05
density = 920.0
position = [0.0, 0.0, 0.0]
[[sphere]]
radius = 0.05
density = 920.0
position = [0.02, 0.0, 0.0]
)");
  const fs::path out = scratch() / "unstable_out";
  fs::remove_all(out);
  const Outcome o = runIcedem(p.string() + " -o " + out.string());
  EXPECT_EQ(o.status, 3) << o.err;
  EXPECT_NE(o.err.find("step "), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("run.max_speed"), std::string::npos) << o.err;
  EXPECT_TRUE(fs::exists(out / "loads.csv"));
  std::ifstream in(out / "summary.json");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("\"status\": \"unstable\""), std::string::npos) << ss.str();
}

// case.resolved.toml is itself a valid case: run from it, icedem resolves it to the same file.
TEST(ResolvedCase, RunsAndResolvesToItself) {
  const fs::path first = scratch() / "resolved_a", second = scratch() / "resolved_b";
  fs::remove_all(first);
  fs::remove_all(second);
  ASSERT_EQ(runIcedem(writeCase("valid.toml", kValid).string() + " -o " + first.string()).status, 0);
  const Outcome o = runIcedem((first / "case.resolved.toml").string() + " -o " + second.string());
  ASSERT_EQ(o.status, 0) << o.err;
  auto body = [](const fs::path &p) {
    std::ifstream in(p);
    std::string line, out;
    while (std::getline(in, line))
      if (line.rfind("# source:", 0) != 0)
        out += line + "\n";
    return out;
  };
  const std::string a = body(first / "case.resolved.toml"), b = body(second / "case.resolved.toml");
  EXPECT_EQ(a, b);
  EXPECT_NE(a.find("[derived]"), std::string::npos);
  EXPECT_NE(a.find("dt_stable_bound = "), std::string::npos);
}

// An error that escapes the run mid-way (here injected with the test-only ICEDEM_TEST_FAULT)
// ends the process with status 1 and its message, never a crash; at set-up it is bad input
// (status 2, nothing written).
TEST(RunError, MidRunErrorEndsWithStatusOneAndItsMessage) {
  const fs::path out = scratch() / "fault";
  fs::remove_all(out);
  ::setenv("ICEDEM_TEST_FAULT", "0:step:50", 1);
  const Outcome o = runIcedem(writeCase("fault.toml", kValid).string() + " -o " + out.string());
  ::setenv("ICEDEM_TEST_FAULT", "0:setup", 1);
  const fs::path out2 = scratch() / "fault_setup";
  fs::remove_all(out2);
  const Outcome s = runIcedem(writeCase("fault.toml", kValid).string() + " -o " + out2.string());
  ::unsetenv("ICEDEM_TEST_FAULT");
  EXPECT_EQ(o.status, 1) << o.err;
  EXPECT_NE(o.err.find("icedem: error: ICEDEM_TEST_FAULT: a fault injected before step 50 on rank 0"),
            std::string::npos)
      << o.err;
  EXPECT_EQ(s.status, 2) << s.err;
  EXPECT_NE(s.err.find("a fault injected at set-up on rank 0"), std::string::npos) << s.err;
  EXPECT_FALSE(fs::exists(out2));
}

TEST(BadInput, WallNamesAreUnique) {
  const std::string wall =
      "[[wall]]\nname = \"side\"\ntype = \"plane\"\npoint = [0.0, 0.0, -1.0]\naxis = [0.0, 0.0, 1.0]\n";
  expectRejected(writeCase("twowalls.toml", std::string(kValid) + wall + wall).string(), {"wall name 'side' is taken"});
}

// A sheet of about 1.65e9 particles (1300 m x 1300 m of 32 mm spheres), below the 2e9 that
// 32-bit ids allow, needs terabytes: refused before anything is built, naming the bytes a
// particle that the engine of this backend holds (1300 B for the fused engine a GPU takes under
// "auto", 1600 B with force rows) and what is free.
TEST(BadInput, RunLargerThanTheMemoryIsRefused) {
  const auto p = writeCase("huge.toml", std::string(kValid));
  const bool gpu = icedem::kDeviceMemory;
  // The incremental state in FP32 takes 372 B a particle less (6 bond slots x 7 reals, 16
  // contact slots x 3 and a wall's 3, 4 B each).
  const bool fp32 = sizeof(icedem::StateReal) == 4;
  const std::string fused = fp32 ? " x 928 B)" : " x 1300 B)", rows = fp32 ? " x 1228 B)" : " x 1600 B)";
  expectRejected(p.string() + " --set plate.length=1300 --set plate.width=1300",
                 {"the run needs about", gpu ? fused : rows, "are free", "more ranks"});
  // With the force rows asked for, each particle counts 1600 B (FP32: 1228 B) on every backend.
  expectRejected(p.string() + " --set plate.length=1300 --set plate.width=1300 --set run.kernel_items=particle",
                 {rows, "are free"});
}
