// Checkpoint and restart: a run split in two halves by a restart ends in the same state, bit for
// bit, as the run in one go; a run stopped by SIGTERM writes a checkpoint and continues from it.
#include "CliRun.hpp"
#include "src/io/Checkpoint.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <csignal>
#include <filesystem>
#include <regex>
#include <string>
#include <thread>
#include <vector>
#include <unistd.h>
#include <sys/wait.h>

namespace fs = std::filesystem;
using namespace icedem::test;

namespace {
// The HSVA cone breaking a small sheet: bonds break and contacts form in both halves.
const std::string kShrink = " --set plate.length=0.6 --set plate.width=0.8 --set structure.position=[0.906,0.4,0.0]"
                            " --set run.snapshot_interval=0.01";

/// Every engine array and the structure state of two checkpoints equal bit for bit; returns how
/// many engine arrays were compared.
int expectSameState(const fs::path &fileA, const fs::path &fileB) {
  const auto a = icedem::readCheckpoint(fileA.string());
  const auto b = icedem::readCheckpoint(fileB.string());
  int compared = 0;
  for (const auto &[name, v] : a.doubles)
    if (name.rfind("engine/", 0) == 0) {
      EXPECT_TRUE(v == b.d(name)) << name << " differs";
      ++compared;
    }
  for (const auto &[name, v] : a.ints)
    if (name.rfind("engine/", 0) == 0) {
      EXPECT_TRUE(v == b.i(name)) << name << " differs";
      ++compared;
    }
  EXPECT_TRUE(a.b("engine/bond_intact") == b.b("engine/bond_intact"));
  EXPECT_EQ(a.d("case0/structure_q"), b.d("case0/structure_q"));
  EXPECT_EQ(a.d("case0/structure_v"), b.d("case0/structure_v"));
  return compared;
}
/// One entry of a summary's "segments": its first and last step and its wall time.
struct Segment {
  double first, last, wall;
};

std::vector<Segment> segmentsOf(const std::string &json) {
  std::vector<Segment> out;
  const std::regex re("\"first_step\": ([0-9]+), \"last_step\": ([0-9]+), \"wall_time_s\": ([-+0-9.eE]+)");
  for (auto it = std::sregex_iterator(json.begin(), json.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back({std::stod((*it)[1]), std::stod((*it)[2]), std::stod((*it)[3])});
  return out;
}
} // namespace

TEST(Restart, SplitRunIsBitIdentical) {
  const fs::path out = fs::temp_directory_path() / ("icedem_restart_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string hsva = sourceDir() + "/cases/hsva/cone_v380.toml" + kShrink;
  ASSERT_TRUE(runQuiet(hsva + " --set run.end_time=0.06", out / "whole"));
  ASSERT_TRUE(runQuiet(hsva + " --set run.end_time=0.03", out / "split"));
  const std::string cmd =
      icedemBinary() + " run --restart " + (out / "split").string() + " --set run.end_time=0.06 -q > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const int compared = expectSameState(out / "whole" / "checkpoint.h5", out / "split" / "checkpoint.h5");
  EXPECT_GE(compared, 25);
  // Bonds broke in the second half, so the halves did real work.
  const std::string s = readFile(out / "split" / "summary.json");
  EXPECT_EQ(jsonNumber(s, "steps"), jsonNumber(readFile(out / "whole" / "summary.json"), "steps"));
  EXPECT_LT(jsonNumber(s, "bonds_intact"), jsonNumber(s, "bonds_initial"));
  // The summary lists both parts of the split run, one after the other, their wall times adding
  // up to the run's; the run in one go has one part.
  const auto parts = segmentsOf(s), whole = segmentsOf(readFile(out / "whole" / "summary.json"));
  ASSERT_EQ(parts.size(), 2u);
  ASSERT_EQ(whole.size(), 1u);
  EXPECT_EQ(parts[0].first, 0.0);
  EXPECT_GT(parts[0].last, 0.0);
  EXPECT_EQ(parts[1].first, parts[0].last);
  EXPECT_EQ(parts[1].last, jsonNumber(s, "steps"));
  EXPECT_EQ(whole[0].last, jsonNumber(s, "steps"));
  EXPECT_NEAR(parts[0].wall + parts[1].wall, jsonNumber(s, "wall_time_s"), 1e-6 * jsonNumber(s, "wall_time_s"));
  std::printf("restart: %d engine arrays equal bit for bit after %g steps\n", compared, jsonNumber(s, "steps"));
  fs::remove_all(out);
}

TEST(Restart, SigtermWritesACheckpointAndTheRunContinues) {
  const fs::path out = fs::temp_directory_path() / ("icedem_sigterm_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string hsva = sourceDir() + "/cases/hsva/cone_v380.toml" + kShrink;
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string args =
        icedemBinary() + " run " + hsva + " --set run.end_time=5.0 -q -o " + out.string() + " > /dev/null 2>&1";
    execl("/bin/sh", "sh", "-c", ("exec " + args).c_str(), (char *)nullptr);
    _exit(127);
  }
  // Let it start stepping, then stop it as a batch scheduler would.
  for (int k = 0; k < 100 && !fs::exists(out / "loads.csv"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  kill(pid, SIGTERM);
  int raw = 0;
  waitpid(pid, &raw, 0);
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 4); // interrupted, checkpoint written
  ASSERT_TRUE(fs::exists(out / "checkpoint.h5"));
  const std::string stopped = readFile(out / "summary.json");
  EXPECT_NE(stopped.find("\"interrupted\""), std::string::npos);
  const double stepsAtStop = jsonNumber(stopped, "steps");
  EXPECT_GT(stepsAtStop, 0.0);
  // Continue to a shorter end than asked at first: the restart may change run.end_time.
  const double tStop = jsonNumber(stopped, "simulated_time_s");
  const std::string cmd = icedemBinary() + " run --restart " + out.string() +
                          " --set run.end_time=" + std::to_string(tStop + 0.005) + " -q > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string done = readFile(out / "summary.json");
  EXPECT_NE(done.find("\"completed\""), std::string::npos);
  EXPECT_GT(jsonNumber(done, "steps"), stepsAtStop);
  fs::remove_all(out);
}

// A checkpoint whose segments disagree in number is refused with its reason; one of an earlier
// version, without segments, continues, and the summary lists the one part it saw.
TEST(Restart, SegmentsOfTheCheckpointAreCheckedAndMayBeAbsent) {
  const fs::path out = fs::temp_directory_path() / ("icedem_segments_" + std::to_string(::getpid()));
  fs::remove_all(out);
  ASSERT_TRUE(runQuiet(sourceDir() + "/cases/hsva/cone_v380.toml" + kShrink + " --set run.end_time=0.002", out));
  const fs::path file = out / "checkpoint.h5";
  const icedem::CheckpointData good = icedem::readCheckpoint(file.string());
  ASSERT_EQ(good.i("run/segment_steps").size(), 2u);
  const long long stepsAtCheckpoint = good.i("run/segment_steps")[1];
  icedem::CheckpointData bad = good;
  bad.ints["run/segment_steps"].push_back(7);
  icedem::writeCheckpoint(file.string(), bad);
  const std::string restart = icedemBinary() + " run --restart " + out.string() + " --set run.end_time=0.004 -q > " +
                              (out / "err.txt").string() + " 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(restart.c_str())), 2);
  EXPECT_NE(readFile(out / "err.txt").find("segments disagree in number"), std::string::npos)
      << readFile(out / "err.txt");
  icedem::CheckpointData earlier = good;
  for (const char *name : {"run/segment_steps", "run/segment_threads_ranks"})
    earlier.ints.erase(name);
  earlier.doubles.erase("run/segment_wall_s");
  earlier.strings.erase("run/segment_backends");
  icedem::writeCheckpoint(file.string(), earlier);
  ASSERT_EQ(WEXITSTATUS(std::system(restart.c_str())), 0) << readFile(out / "err.txt");
  const auto parts = segmentsOf(readFile(out / "summary.json"));
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].first, double(stepsAtCheckpoint));
  EXPECT_GT(parts[0].last, parts[0].first);
  fs::remove_all(out);
}

TEST(Restart, OnlyRunSettingsMayChange) {
  const fs::path out = fs::temp_directory_path() / ("icedem_restart_bad_" + std::to_string(::getpid()));
  fs::remove_all(out);
  ASSERT_TRUE(runQuiet(sourceDir() + "/cases/hsva/cone_v380.toml" + kShrink + " --set run.end_time=0.002", out));
  const std::string cmd = icedemBinary() + " run --restart " + out.string() + " --set contact.mu_pp=0.3 -q > " +
                          (out / "err.txt").string() + " 2>&1";
  const int raw = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(raw), 2);
  EXPECT_NE(readFile(out / "err.txt").find("only run.* settings"), std::string::npos);
  fs::remove_all(out);
}

// --wall-limit: a job with a time slot stops itself in time, with a checkpoint to continue from.
TEST(Restart, WallLimitStopsWithACheckpoint) {
  const fs::path out = fs::temp_directory_path() / ("icedem_wall_limit_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string cmd = icedemBinary() + " run " + sourceDir() + "/cases/hsva/cone_v380.toml" + kShrink +
                          " --set run.end_time=5.0 --wall-limit 1.0 -q -o " + out.string() + " > /dev/null 2>&1";
  const int raw = std::system(cmd.c_str());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(WEXITSTATUS(raw), 4);
  EXPECT_LT(seconds, 30.0); // 5 s of simulated time would take minutes
  EXPECT_TRUE(fs::exists(out / "checkpoint.h5"));
  const std::string s = readFile(out / "summary.json");
  EXPECT_NE(s.find("\"interrupted\""), std::string::npos);
  EXPECT_LT(jsonNumber(s, "simulated_time_s"), 5.0);
  fs::remove_all(out);
}

// Soak: a breaking-ice run stopped by SIGTERM at random moments several times in a row, restarted
// each time, ends in the state of the run made in one go, bit for bit (every engine array, the
// structure, the load statistics). The stops fall at steps set by the wall clock (delays drawn
// from a fixed seed), so each repetition interrupts it elsewhere.
TEST(Restart, SoakOfRandomSigtermsEndsAsTheUninterruptedRun) {
  const fs::path out = fs::temp_directory_path() / ("icedem_soak_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string hsva = sourceDir() + "/cases/hsva/cone_v380.toml" + kShrink + " --set run.end_time=0.15";
  ASSERT_TRUE(runQuiet(hsva, out / "whole"));
  std::srand(unsigned(::getpid()));
  int stops = 0;
  for (int attempt = 0; attempt < 4; ++attempt) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      const std::string args = attempt == 0 ? icedemBinary() + " run " + hsva + " -q -o " + (out / "soak").string()
                                            : icedemBinary() + " run --restart " + (out / "soak").string() + " -q";
      execl("/bin/sh", "sh", "-c", ("exec " + args + " > /dev/null 2>&1").c_str(), (char *)nullptr);
      _exit(127);
    }
    // (at least 1 s: past the set-up, where the signal handlers are not yet installed)
    std::this_thread::sleep_for(std::chrono::milliseconds(1000 + std::rand() % 1200));
    kill(pid, SIGTERM);
    int raw = 0;
    waitpid(pid, &raw, 0);
    ASSERT_TRUE(WIFEXITED(raw));
    const int status = WEXITSTATUS(raw);
    ASSERT_TRUE(status == 4 || status == 0) << "status " << status;
    if (status == 0)
      break; // it finished before the signal
    ++stops;
  }
  // The rest of the run, uninterrupted (a no-op if the last part completed).
  const std::string cmd = icedemBinary() + " run --restart " + (out / "soak").string() + " -q > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const int compared = expectSameState(out / "whole" / "checkpoint.h5", out / "soak" / "checkpoint.h5");
  const std::string sw = readFile(out / "whole" / "summary.json"), ss = readFile(out / "soak" / "summary.json");
  for (const char *key : {"steps", "bonds_intact", "F0_N", "mean_N", "Fx_step_max_N"})
    EXPECT_EQ(jsonNumber(ss, key), jsonNumber(sw, key)) << key;
  std::printf("soak: stopped %d times by SIGTERM, restarted each time; %d engine arrays equal bit for bit\n", stops,
              compared);
  fs::remove_all(out);
}

// A full disk, as a file-size limit (ulimit -f) that the snapshots outgrow mid-run: the run ends
// with status 1 and a message naming the file, and the last good checkpoint (written every
// 0.05 s of wall time: a GPU outgrew the limit within half a second) is kept and restarts to the end.
TEST(Restart, FullDiskEndsWithItsMessageAndTheLastCheckpointRestarts) {
  const fs::path out = fs::temp_directory_path() / ("icedem_fulldisk_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string hsva =
      sourceDir() + "/cases/hsva/cone_v380.toml" + kShrink +
      " --set run.end_time=0.5 --set run.snapshot_interval=0.002 --set run.checkpoint_interval=0.05";
  const std::string cmd = "ulimit -f 1500; " + icedemBinary() + " run " + hsva + " -q -o " + out.string() + " > " +
                          (out.string() + ".log") + " 2>&1";
  const int raw = std::system(("sh -c '" + cmd + "'").c_str());
  const std::string log = readFile(out.string() + ".log");
  ASSERT_TRUE(WIFEXITED(raw)) << log;
  EXPECT_EQ(WEXITSTATUS(raw), 1) << log;
  EXPECT_NE(log.find("cannot write"), std::string::npos) << log;
  ASSERT_TRUE(fs::exists(out / "checkpoint.h5")) << "the last good checkpoint is kept";
  const std::string again = icedemBinary() + " run --restart " + out.string() +
                            " --set run.end_time=0.08 --set run.snapshot_interval=0.04 -q > /dev/null 2>&1";
  EXPECT_EQ(std::system(again.c_str()), 0);
  EXPECT_NE(readFile(out / "summary.json").find("\"completed\""), std::string::npos);
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}
