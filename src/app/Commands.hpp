#pragma once
/// \brief The `icedem` sub-commands, callable without Kokkos headers (the CLI front end is
/// host-only code).
#include "../analysis/Iso19906.hpp"

#include <string>
#include <vector>

namespace icedem {

/// \brief Exit statuses of the CLI.
enum ExitStatus : int { kExitOk = 0, kExitError = 1, kExitBadInput = 2, kExitUnstable = 3, kExitInterrupted = 4 };

struct RunOptions {
  std::vector<std::string> casePaths; ///< one case, or several run side by side as one batch
  std::string outDir;                 ///< empty: runs/<case name>; a batch: DIR/<case name> for each
  std::vector<std::string> sets;      ///< key=value overrides
  std::string restartDir;             ///< continue the run in this folder from its checkpoint.h5
  double wallLimit = 0.0;             ///< > 0: after this many seconds of wall time, checkpoint and stop (exit 4)
  int threads = 0;                    ///< 0: the backend's default
  bool quiet = false;                 ///< no progress line
};

struct BenchOptions {
  std::string casePath = "cases/hsva/cone_v380.toml"; ///< the sheet's material, water and cone
  std::string sizes = "1e4,1e5,1e6";                  ///< total particles per measurement
  int steps = 2000, warmup = 500;
  int batch = 1;                ///< sheets side by side in one engine (each of sizes / batch)
  int threads = 0;              ///< 0: the backend's default
  std::string items = "auto";   ///< work items of the bond and contact kernels: auto, particle, slot, fused
  std::string closing = "auto"; ///< passes of the closing kernel: auto, reduce, split
  std::string drift = "fused";  ///< the drift: fused into the closing kernel, or separate
  std::string ahead = "auto";   ///< the next step's bonds and contacts launched early: auto, on, off
  std::string fold = "auto";    ///< the kernel launched ahead closes the unlisted particles: auto, on, off
  std::string outDir = "runs/bench";
  std::string label;             ///< free text for the CSV (machine, card, date)
  std::vector<std::string> sets; ///< key=value overrides of the case
};

struct IsoOptions {
  std::string casePath;          ///< the case whose ice and cone the methods take
  std::vector<std::string> sets; ///< key=value overrides of the case
  bool json = false;             ///< JSON on stdout instead of the table
  IsoOverrides overrides;        ///< values the case does not hold (rubble, ride-up, strength)
};

struct SweepOptions {
  std::string casePath;            ///< the case whose variants are run
  std::vector<std::string> varies; ///< key=value1,value2,...: every combination is a variant
  std::vector<std::string> sets;   ///< key=value overrides of every variant
  std::string outDir;              ///< empty: runs/sweep_<case name>
  double wallLimit = 0.0; ///< > 0: checkpoint and stop after this many seconds (the sweep goes on when given again)
  int threads = 0;        ///< 0: the backend's default
  bool quiet = false;     ///< no progress line
  bool tableOnly = false; ///< only write sweep.csv from the variants' summaries
  bool noChart = false;   ///< no sweep.png
};

/// \brief `icedem bench`: particle-steps/s over sheet sizes into OUT/bench.csv (appended).
int benchMain(const BenchOptions &options, const char *argv0);

/// \brief Initializes Kokkos (threads as given), runs `icedem run`, finalizes.
int runMain(const RunOptions &options, const char *argv0);
/// \brief `icedem analyze loads.h5`: the load statistics of a finished run, as JSON on stdout.
int analyzeMain(const std::string &path);
/// \brief `icedem iso`: the ISO 19906 level-ice actions (Croasdale, Ralston) for the case's ice and
/// cone, as a table or JSON on stdout; 2 for a case without an upward or downward cone.
int isoMain(const IsoOptions &options);
/// \brief `icedem sweep`: every combination of the varied values as a variant of the case, run as
/// one batch per set of variants sharing their laws, into DIR/sweep.csv and DIR/sweep.png.
int sweepMain(const SweepOptions &options, const char *argv0);
/// \brief Initializes Kokkos and prints its version, backend, threads and device.
int infoMain(int threads, const char *argv0);

} // namespace icedem
