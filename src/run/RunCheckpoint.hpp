#pragma once
/// \brief A run's checkpoint.h5: the engine's state and every case's own (structure, running
/// sums, peaks); the records and snapshots stay in their files, and a restart keeps those up to
/// the checkpoint's step.
#include "../io/Checkpoint.hpp"
#include "../sim/Simulation.hpp"
#include "CaseRun.hpp"

#include <memory>
#include <vector>

namespace icedem {

/// One part of a run, from its start or a restart to its stop: where it ran (backend, threads
/// or GPU threads, ranks), its steps [firstStep, lastStep) and the wall time of its step loop.
/// A run continued from its checkpoint elsewhere (another machine, the CPU after the GPU) lists
/// each part.
struct RunSegment {
  std::string backend;
  int threads = 0, ranks = 1;
  long long firstStep = 0, lastStep = 0;
  double wall = 0.0;
};

/// What a checkpoint holds of the run before it: its wall time and its segments (none from a
/// checkpoint of an earlier version, which did not keep them).
struct RunHistory {
  double wallBefore = 0.0;
  std::vector<RunSegment> segments;
};

/// Writes root/checkpoint.h5 (rank 0; every rank flushes its records) with `wallTime`, the wall
/// time of the whole run so far, and its `segments`, the current one last.
void saveRun(const Simulation &sim, const std::vector<std::unique_ptr<CaseRun>> &cases, double wallTime,
             const std::vector<RunSegment> &segments, bool writer, const fs::path &root);

/// Puts the engine and every case back as they were at the checkpoint; returns the run before
/// it. A damaged entry throws (runtime_error or out_of_range).
RunHistory restoreRun(Simulation &sim, const CheckpointData &checkpoint, std::vector<std::unique_ptr<CaseRun>> &cases,
                      bool batch);

} // namespace icedem
