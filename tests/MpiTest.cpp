// The MPI domain decomposition (built with -DICEDEM_ENABLE_MPI=ON): the HSVA cone breaking a
// small sheet, run by `mpirun -np 2` (oversubscribed where the machine has fewer cores), against
// the same run on one rank. The trajectory is the same bit for bit: every force of a particle
// is summed in an order fixed by the particle, and the structure's load in fixed point.
#include "CliRun.hpp"
#include "src/io/Checkpoint.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace icedem::test;

namespace {

const std::string kShrink = " --set plate.length=0.6 --set plate.width=0.8 --set structure.position=[0.906,0.4,0.0]"
                            " --set run.snapshot_interval=0.02";

std::string mpirun(int ranks) {
  return std::string(ICEDEM_MPIEXEC) + " --oversubscribe --allow-run-as-root -np " + std::to_string(ranks) +
         " -x OMP_PROC_BIND -x ICEDEM_CHECK_HALO ";
}

/// `icedem run ARGS` on `ranks` ranks (1: without mpirun), output in out; the exit status.
int runOn(int ranks, const std::string &args, const fs::path &out, const std::string &log = "/dev/null") {
  const std::string cmd = (ranks > 1 ? mpirun(ranks) : std::string()) + icedemBinary() + " run " + args +
                          " --threads 1 -q -o " + out.string() + " > " + log + " 2>&1";
  const int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

/// The particle state of a checkpoint by particle id: x v w f t, then the intact bonds.
std::map<int, std::vector<double>> byId(const icedem::CheckpointData &c) {
  const auto &id = c.i("engine/id");
  const size_t n = id.size(), cap = c.b("engine/bond_intact").size() / n;
  std::map<int, std::vector<double>> out;
  for (size_t k = 0; k < n; ++k) {
    std::vector<double> v;
    for (const char *name : {"engine/x", "engine/v", "engine/w", "engine/f", "engine/t"})
      for (int d = 0; d < 3; ++d)
        v.push_back(c.d(name)[3 * k + d]);
    int intact = 0;
    for (size_t s = 0; s < cap; ++s)
      intact += c.b("engine/bond_intact")[k * cap + s];
    v.push_back(intact);
    out[int(id[k])] = v;
  }
  return out;
}

/// Counts the particles whose state differs between two checkpoints (bit for bit).
int differing(const fs::path &a, const fs::path &b) {
  const auto A = byId(icedem::readCheckpoint(a.string())), B = byId(icedem::readCheckpoint(b.string()));
  EXPECT_EQ(A.size(), B.size());
  int bad = 0;
  for (const auto &[id, v] : A)
    bad += (B.count(id) && B.at(id) == v) ? 0 : 1;
  return bad;
}

} // namespace

TEST(Mpi, TwoAndThreeRanksGiveTheOneRankTrajectoryBitForBit) {
  const fs::path out = fs::temp_directory_path() / ("icedem_mpi_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string hsva = sourceDir() + "/cases/hsva/cone_v380.toml" + kShrink + " --set run.end_time=0.06";
  ASSERT_EQ(runOn(1, hsva, out / "one"), 0);
  ASSERT_EQ(runOn(2, hsva, out / "two"), 0);
  ASSERT_EQ(runOn(3, hsva, out / "three"), 0);
  // The fused kernel on two ranks: a bond to a ghost is evaluated from this rank's end, as every
  // bond is there.
  ASSERT_EQ(runOn(2, hsva + " --set run.kernel_items=fused", out / "two_fused"), 0);
  const std::string s1 = readFile(out / "one" / "summary.json"), s2 = readFile(out / "two" / "summary.json");
  EXPECT_EQ(jsonNumber(s2, "ranks"), 2);
  // Bonds broke and the cone was loaded: the comparison covers breaking and contact.
  EXPECT_LT(jsonNumber(s1, "bonds_intact"), jsonNumber(s1, "bonds_initial"));
  EXPECT_GT(jsonNumber(s1, "F0_N"), 1.0);
  EXPECT_EQ(differing(out / "one" / "checkpoint.h5", out / "two" / "checkpoint.h5"), 0);
  EXPECT_EQ(differing(out / "one" / "checkpoint.h5", out / "three" / "checkpoint.h5"), 0);
  EXPECT_EQ(differing(out / "one" / "checkpoint.h5", out / "two_fused" / "checkpoint.h5"), 0);
  // The load statistics and the record files are those of the one-rank run.
  for (const char *key : {"F0_N", "Fb_N", "mean_N", "std_N", "bonds_intact", "steps"})
    EXPECT_EQ(jsonNumber(s1, key), jsonNumber(s2, key)) << key;
  EXPECT_EQ(readFile(out / "one" / "loads.csv").size(), readFile(out / "two" / "loads.csv").size());
  std::printf("mpi: %g steps, %g of %g bonds intact, F0 %g N, identical on 1, 2 and 3 ranks and fused on 2\n",
              jsonNumber(s1, "steps"), jsonNumber(s1, "bonds_intact"), jsonNumber(s1, "bonds_initial"),
              jsonNumber(s1, "F0_N"));
  fs::remove_all(out);
}

TEST(Mpi, GhostsAndMigrationMatchABruteForceGather) {
  // ICEDEM_CHECK_HALO=1: after every rebuild and every ghost update, each rank checks its
  // particles against all particles of the run gathered (each owned once, every ghost an exact
  // copy of its owner's, every particle in reach of an owned one held).
  const fs::path out = fs::temp_directory_path() / ("icedem_halo_" + std::to_string(::getpid()));
  fs::remove_all(out);
  ::setenv("ICEDEM_CHECK_HALO", "1", 1);
  const std::string hsva = sourceDir() + "/cases/hsva/cone_v380.toml" + kShrink + " --set run.end_time=0.05";
  const std::string log = (fs::temp_directory_path() / ("icedem_halo_" + std::to_string(::getpid()) + ".log")).string();
  const int rc = runOn(3, hsva, out, log);
  ::unsetenv("ICEDEM_CHECK_HALO");
  const std::string text = readFile(log);
  ASSERT_EQ(rc, 0) << text;
  const auto at = text.find("halo check: ");
  ASSERT_NE(at, std::string::npos) << text;
  const long long rebuilds = std::stoll(text.substr(at + 12));
  EXPECT_GE(rebuilds, 5); // particles did migrate between slabs several times
  std::printf("mpi: %s", text.substr(at).c_str());
  fs::remove_all(out);
  fs::remove(log);
}

TEST(Mpi, RestartFromTwoRanksOntoOneAndBack) {
  const fs::path out = fs::temp_directory_path() / ("icedem_mpirestart_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string hsva = sourceDir() + "/cases/hsva/cone_v380.toml" + kShrink;
  ASSERT_EQ(runOn(1, hsva + " --set run.end_time=0.06", out / "whole"), 0);
  // 2 ranks to 0.02 s, then 1 rank to 0.04 s, then 2 ranks to 0.06 s.
  ASSERT_EQ(runOn(2, hsva + " --set run.end_time=0.02", out / "split"), 0);
  const std::string restart = "--restart " + (out / "split").string();
  for (auto [ranks, end] : {std::pair<int, const char *>{1, "0.04"}, {2, "0.06"}}) {
    const std::string cmd = (ranks > 1 ? mpirun(ranks) : std::string()) + icedemBinary() + " run " + restart +
                            " --set run.end_time=" + end + " --threads 1 -q > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  EXPECT_EQ(differing(out / "whole" / "checkpoint.h5", out / "split" / "checkpoint.h5"), 0);
  const auto a = icedem::readCheckpoint((out / "whole" / "checkpoint.h5").string());
  const auto b = icedem::readCheckpoint((out / "split" / "checkpoint.h5").string());
  EXPECT_EQ(a.d("case0/structure_q"), b.d("case0/structure_q"));
  EXPECT_EQ(a.d("case0/structure_v"), b.d("case0/structure_v"));
  fs::remove_all(out);
}

namespace {

struct Outcome {
  int status = -1;
  double seconds = 0.0;
  std::string log;
};

/// `icedem run ARGS` on `ranks` ranks with ICEDEM_TEST_FAULT=fault, under a time limit of `limit`
/// seconds (timeout(1): a hang ends as status 124 instead of holding the suite).
Outcome runWithFault(int ranks, const std::string &fault, const std::string &args, const fs::path &out, int limit) {
  const std::string log = out.string() + ".log";
  const std::string cmd = "ICEDEM_TEST_FAULT=" + fault + " timeout -s KILL " + std::to_string(limit) + " " +
                          mpirun(ranks) + "-x ICEDEM_TEST_FAULT " + icedemBinary() + " run " + args +
                          " --threads 1 -q -o " + out.string() + " > " + log + " 2>&1";
  const auto t0 = std::chrono::steady_clock::now();
  const int raw = std::system(cmd.c_str());
  Outcome o;
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  o.log = readFile(log);
  fs::remove(log);
  return o;
}

} // namespace

// An error on one rank ends every rank with that rank's message and status, within seconds; no
// rank waits for ever in a collective. The limits: the run itself takes a few seconds on 2 ranks
// (0.06 s of this case: about 10 s oversubscribed on a loaded 2-core machine); a hang would
// hold it until the limit.
TEST(Mpi, OneRankFailingAtSetUpEndsEveryRankAsBadInput) {
  const fs::path out = fs::temp_directory_path() / ("icedem_mpifault_setup_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string hsva = sourceDir() + "/cases/hsva/cone_v380.toml" + kShrink + " --set run.end_time=0.02";
  const Outcome o = runWithFault(2, "1:setup", hsva, out, 120);
  EXPECT_EQ(o.status, 2) << o.log;
  EXPECT_NE(o.log.find("(rank 1) ICEDEM_TEST_FAULT: a fault injected at set-up on rank 1"), std::string::npos) << o.log;
  EXPECT_LT(o.seconds, 60.0);
  EXPECT_FALSE(fs::exists(out)) << "bad input must stop before anything is written";
  std::printf("mpi: rank 1 failing at set-up: status %d on mpirun after %.1f s\n", o.status, o.seconds);
  fs::remove_all(out);
}

TEST(Mpi, OneRankFailingMidRunEndsEveryRankWithItsMessage) {
  const fs::path out = fs::temp_directory_path() / ("icedem_mpifault_step_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string hsva = sourceDir() + "/cases/hsva/cone_v380.toml" + kShrink + " --set run.end_time=0.06";
  const Outcome o = runWithFault(2, "1:step:2000", hsva, out, 120);
  EXPECT_EQ(o.status, 1) << o.log;
  EXPECT_NE(o.log.find("(rank 1) ICEDEM_TEST_FAULT: a fault injected before step 2000 on rank 1"), std::string::npos)
      << o.log;
  EXPECT_LT(o.seconds, 60.0);
  std::printf("mpi: rank 1 failing before step 2000: status %d on mpirun after %.1f s\n", o.status, o.seconds);
  fs::remove_all(out);
}
