#pragma once
/// \brief One run of a case list: the engine set up from the cases (or their checkpoint), stepped,
/// checkpointed and summed up. `icedem run` and `icedem sweep` run through it.
#include "../io/Checkpoint.hpp"
#include "Batch.hpp"
#include "Driver.hpp"
#include "Stages.hpp"

namespace icedem {

/// Runs `cases` (a new run, or the one `checkpoint` holds) in the run folder `root` and returns
/// the exit status. Kokkos must be initialized. Under mpirun every rank runs the same steps;
/// rank 0 alone writes the files and the messages, from numbers every rank holds (loads are
/// reduced over the ranks), and every set-up error is agreed by all ranks, so none is left waiting.
int runCases(CaseList &cases, const CheckpointData *checkpoint, const fs::path &root, const RunOptions &options,
             const Comm &comm, const InjectedFault &fault, Clock::time_point processStart);

} // namespace icedem
