// `icedem bench`: its CSV row, and what the engine holds in memory while it steps, counted from
// Kokkos' allocation events (src/sim/MemoryWatch.hpp); the kernel timers of a run.
#include "CliRun.hpp"
#include "src/sim/Simulation.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <unistd.h>
#include <vector>

using namespace icedem::test;
namespace fs = std::filesystem;

TEST(Bench, PeakMemoryOfASortAndARebuildIsTheStateAndOneField) {
  const fs::path out = fs::temp_directory_path() / ("icedem_bench_" + std::to_string(getpid()));
  fs::remove_all(out);
  const std::string cmd =
      icedemBinary() + " bench " + sourceDir() +
      "/cases/hsva/cone_v380.toml --particles 3000 --steps 10 --warmup 10 --threads 1 --items particle -o " +
      out.string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const auto rows = readCsv(out / "bench.csv");
  ASSERT_EQ(rows.size(), 2u); // the header and one size
  const auto &names = rows[0], &values = rows[1];
  ASSERT_EQ(names.size(), values.size());
  std::map<std::string, std::string> r;
  for (size_t k = 0; k < names.size(); ++k)
    r[names[k]] = values[k];
  const double state = std::stod(r.at("state_bytes_per_particle"));
  const double held = std::stod(r.at("held_bytes_per_particle"));
  const double peak = std::stod(r.at("peak_bytes_per_particle"));
  EXPECT_GE(std::stoi(r.at("sorts")), 1); // the bench sorts once inside the watch
  // What the engine holds between steps is its state arrays and the cell list, which stateBytes
  // counts; the sort and the rebuild leave it as large as they found it (their arrays of the
  // same sizes, their scratch freed).
  EXPECT_NEAR(held, state, 0.02 * state);
  // A sort holds one field in both orders at a time, the largest being the contact history (12
  // slots of 24 B on this sheet: 22% of the 1311 B state of an engine with force rows, which
  // --items particle gives on every backend), and the inverse permutation (4 B);
  // the rebuild that follows writes the rows in place. A rebuild beside the old list (a second
  // set of contact rows: 388 B, 30%) would exceed the bound, and a sort that copied the whole
  // state would double it.
  EXPECT_GT(peak, held);
  EXPECT_LT(peak - held, 0.27 * state);
  fs::remove_all(out);
}

// The folded buffers (72 B a particle) are allocated only beside the room that a sort and a
// rebuild may take after them: the 100 008 054 particles of the FP32 state that fill an H100 of
// 85.5 GB leave 15.5 GB free (70.0 GB in use, docs/performance.md), short of their 7.2 GB and
// the 18.0 GB of room, so such a sheet closes its steps in place; a sheet of 4e6 particles in
// FP64 (4.5 GB held) folds on that card. An unknown free memory folds.
TEST(Memory, FoldedBuffersLeaveRoomForASort) {
  using icedem::Simulation;
  EXPECT_FALSE(Simulation::foldBuffersFit(15'500'000'000ll, 100'008'054ll));
  EXPECT_TRUE(Simulation::foldBuffersFit(81'000'000'000ll, 4'001'763ll));
  const long long n = 1'000'000, need = n * (72 + Simulation::kFoldRoomBytesPerParticle) + (32ll << 20);
  EXPECT_TRUE(Simulation::foldBuffersFit(need, n));
  EXPECT_FALSE(Simulation::foldBuffersFit(need - 1, n));
  EXPECT_TRUE(Simulation::foldBuffersFit(-1, n));
}

// run.kernel_timers: off, a run's summary times no kernel (not even the engine's set-up, its first
// sort, list build and force evaluation); on, every labelled kernel of the steps, the drift too
// (which only a step runs) and the closing kernel (under the default wall list "icedem::water_kick").
TEST(KernelTimers, ASummaryTimesKernelsOnlyWhenAsked) {
  const fs::path out = fs::temp_directory_path() / ("icedem_timers_" + std::to_string(getpid()));
  fs::remove_all(out);
  const std::string base = sourceDir() + "/cases/hsva/cone_short.toml --threads 1 --set run.end_time=0.0005 " +
                           "--set run.snapshot_interval=0 --set run.kernel_timers=";
  ASSERT_TRUE(runQuiet(base + "false", out / "off"));
  ASSERT_TRUE(runQuiet(base + "true", out / "on"));
  const std::string off = readFile(out / "off" / "summary.json"), on = readFile(out / "on" / "summary.json");
  EXPECT_TRUE(std::regex_search(off, std::regex("\"kernel_seconds\": \\{\\s*\\}"))) << off;
  for (const char *label : {"icedem::integrate_drift", "icedem::water_kick"})
    EXPECT_GT(jsonNumber(on, label), 0.0) << label;
  fs::remove_all(out);
}
