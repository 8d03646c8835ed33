// One run of a case list, from set-up to summaries.
#include "RunCases.hpp"
#include "../sim/StructureCoupling.hpp"
#include "Backend.hpp"
#include "Outputs.hpp"
#include "RunCheckpoint.hpp"
#include "Summary.hpp"

#include <cstdio>

namespace icedem {

int runCases(CaseList &cases, const CheckpointData *checkpoint, const fs::path &root, const RunOptions &options,
             const Comm &comm, const InjectedFault &fault, Clock::time_point processStart) {
  const bool writer = comm.root();
  Scene merged;
  SimParams params;
  if (const int agreed = runStage(comm, [&] {
        checkMemory(cases, comm);
        placeCases(cases, merged, params);
      }))
    return agreed;
  // From here on rank 0 writes in the run folder: every rank has read all it needs of it.
  for (auto &c : cases)
    if (const int agreed = runStage(comm, [&] { prepareCaseFolder(*c, params, root, cases.size(), writer); }))
      return agreed;
  Simulation sim(params, merged);
  sim.timers().enabled = cases[0]->config.run.kernelTimers;
  for (auto &c : cases) {
    attachStructure(*c, params.dt);
    if (const int agreed = runStage(comm, [&] { openRecords(*c, checkpoint, writer); }))
      return agreed;
  }
  for (auto &c : cases)
    if (c->hasStructure())
      placeStructure(sim, c->legWalls, *c->structure, c->towing);
  RunHistory history; // the wall time and the segments of the earlier parts of the run
  if (checkpoint) {   // the engine and every case exactly as they were at the checkpoint
    if (const int agreed = runStage(comm, [&] {
          try {
            history = restoreRun(sim, *checkpoint, cases, cases.size() > 1);
          } catch (const std::exception &e) { // a damaged entry: runtime_error, or out_of_range
            throw ConfigError((root / "checkpoint.h5").string() + ": " + e.what());
          }
        }))
      return agreed;
    continueSnapshots(cases, sim.time(), writer);
  } else {
    std::vector<CaseRun *> due;
    for (auto &c : cases)
      if (c->snapshotEvery > 0)
        due.push_back(c.get());
    writeSnapshots(sim, due, writer);
  }
  // This part of the run as the last segment, up to the current step and `wall` seconds.
  const long long firstStep = sim.steps();
  auto segments = [&](double wall) {
    std::vector<RunSegment> all = history.segments;
    all.push_back(RunSegment{backendName(), backendThreads(), comm.size(), firstStep, sim.steps(), wall});
    return all;
  };
  auto save = [&](double wall) { saveRun(sim, cases, history.wallBefore + wall, segments(wall), writer, root); };
  const StepLoopOutcome loop =
      stepCases(sim, cases, params, options, comm, fault, processStart, checkpoint != nullptr, save);
  bool anyFailure = false;
  for (auto &c : cases)
    anyFailure = anyFailure || !c->failure.empty();
  if (!anyFailure && (loop.interrupted || cases[0]->config.run.checkpointInterval > 0))
    save(loop.wall);
  const int status = writeSummaries(cases, sim, loop, history.wallBefore, segments(loop.wall), root, comm);
  if (writer && (sim.haloChecks().first > 0 || sim.haloChecks().second > 0))
    std::fprintf(stderr, "icedem: halo check: %lld rebuilds and %lld ghost updates verified on %d ranks\n",
                 sim.haloChecks().first, sim.haloChecks().second, comm.size());
  if (status == kExitOk && !options.quiet && writer)
    std::fprintf(stderr, "icedem: %lld steps of %d particles in %.2f s (%.3g particle-steps/s, %s, %d threads); %s\n",
                 sim.steps() - loop.firstStep, sim.particleCount(), loop.wall,
                 loop.particleSteps / std::max(loop.wall, 1e-12), backendName().c_str(), backendThreads(),
                 cases.size() > 1 ? "a summary.json in each case folder" : (cases[0]->out / "summary.json").c_str());
  return status;
}

} // namespace icedem
