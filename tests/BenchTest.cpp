// `icedem bench`: its CSV row, and what the engine holds in memory while it steps, counted from
// Kokkos' allocation events (src/sim/MemoryWatch.hpp); the kernel timers of a run.
#include "CliRun.hpp"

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
