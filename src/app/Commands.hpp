#pragma once
/// \brief The `icedem` sub-commands, callable without Kokkos headers (the CLI front end is
/// host-only code).
#include <string>
#include <vector>

namespace icedem {

/// \brief Exit statuses of the CLI.
enum ExitStatus : int { kExitOk = 0, kExitError = 1, kExitBadInput = 2, kExitUnstable = 3, kExitInterrupted = 4 };

struct RunOptions {
  std::vector<std::string> casePaths; ///< one case, or several run side by side as one batch
  std::string outDir;                 ///< empty: runs/<case name>; a batch: DIR/<case name> for each
  std::vector<std::string> sets;      ///< key=value overrides
  std::string restartDir; ///< continue the run in this folder from its checkpoint.h5
  int threads = 0;                    ///< 0: the backend's default
  bool quiet = false;                 ///< no progress line
};

/// \brief Initializes Kokkos (threads as given), runs `icedem run`, finalizes.
int runMain(const RunOptions &options, const char *argv0);
/// \brief `icedem analyze loads.h5`: the load statistics of a finished run, as JSON on stdout.
int analyzeMain(const std::string &path);
/// \brief Initializes Kokkos and prints its version, backend, threads and device.
int infoMain(int threads, const char *argv0);

} // namespace icedem
