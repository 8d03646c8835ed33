// `icedem run`: one case or a batch, from its case files or a checkpoint, to its records and summary.
#include "../parallel/Comm.hpp"
#include "../run/RunCases.hpp"
#include "../run/RunInputs.hpp"
#include "Commands.hpp"
#include "KokkosSession.hpp"

namespace icedem {

int runMain(const RunOptions &options, const char *argv0) {
  // --wall-limit counts from here: the set-up (a random packing, reading a checkpoint) uses the
  // job slot's time too.
  const auto processStart = Clock::now();
  const Comm &comm = Comm::world();
  const InjectedFault fault = InjectedFault::fromEnvironment();
  // Every input (checkpoint, resolved case files, load records) is read by every rank before any
  // rank writes anything.
  CaseList cases;
  CheckpointData checkpoint;
  fs::path root; // the run folder: checkpoint.h5 and, for a batch, one folder per case
  if (const int agreed = runStage(comm, [&] { readRunInputs(options, comm, fault, cases, checkpoint, root); }))
    return agreed;
  const bool restart = !options.restartDir.empty();
  if (!restart)
    root = assignFolders(cases, options.outDir);
  KokkosSession kokkos(options.threads, argv0);
  return runCases(cases, restart ? &checkpoint : nullptr, root, options, comm, fault, processStart);
}

} // namespace icedem
