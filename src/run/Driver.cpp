// The step loop of a run.
#include "Driver.hpp"
#include "../sim/StructureCoupling.hpp"
#include "LoadRecords.hpp"
#include "Outputs.hpp"
#include "Progress.hpp"

#include <iostream>
#include <sstream>

namespace icedem {

namespace {

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Why a case's state is not to be trusted (empty if it is): non-finite numbers, or a particle
/// above run.max_speed.
std::string healthFailure(const CaseRun &c, const Simulation &sim, const Diagnostics &d, double dt) {
  if (!d.nonFinite && !(d.maxSpeed > c.config.run.maxSpeed))
    return {}; // the usual case, at every record: no message built
  std::ostringstream s;
  if (d.nonFinite)
    s << "step " << sim.steps() << " (t = " << sim.time() << " s): non-finite position or velocity (NaN/Inf); "
      << "the time step " << dt << " s is likely too large for the stiffness, or the input is degenerate";
  else
    s << "step " << sim.steps() << " (t = " << sim.time() << " s): particle " << d.fastestId - c.firstParticle
      << " moves at " << d.maxSpeed << " m/s, above run.max_speed = " << c.config.run.maxSpeed
      << " m/s: runaway kinetic energy (unstable integration or overlapping input)";
  return s.str();
}

/// A case after the engine's step: its structure advanced, its loads summed, its record and
/// health check when due, a snapshot asked for when due, and done at its end (or when its beam
/// has failed). Returns true when the run must stop: a blown-up case would spoil the shared
/// cell grid.
bool afterStep(CaseRun &c, Simulation &sim, double dt, std::vector<CaseRun *> &snapshotsDue) {
  bool stop = false;
  accumulateWallForces(c, sim);
  if (c.hasStructure())
    advanceStructure(sim, c.legWalls, *c.structure, c.towing);
  c.stepsDone = sim.steps();
  if (c.recordsAfter(sim.steps())) {
    const Diagnostics d = sim.diagnostics(c.firstParticle, c.idEnd());
    c.failure = healthFailure(c, sim, d, dt);
    recordCase(c, sim, d);
    stop = !c.failure.empty();
    if (c.config.bending.present && c.bendingTest->failed())
      c.done = true; // the beam has failed: the curve is complete
  }
  if (c.snapshotsAfter(sim.steps()))
    snapshotsDue.push_back(&c);
  if (sim.steps() >= c.totalSteps)
    c.done = true;
  return stop;
}

/// Particles of the cases still running (a batch freezes those that have finished: they cost
/// nothing).
double activeParticles(const CaseList &cases) {
  double n = 0.0;
  for (const auto &c : cases)
    if (!c->done)
      n += double(c->nParticles);
  return n;
}

bool allDone(const CaseList &cases) {
  for (const auto &c : cases)
    if (!c->done)
      return false;
  return true;
}

/// Whether anything reads the particles' positions or velocities after step `step`: a record or a
/// snapshot of a running case, a case's end (its last record, and its freezing in a batch), or the
/// run's end. Only a step after which nothing does may fuse the next step's drift.
bool stateReadAfter(const CaseList &cases, long long step, long long runSteps) {
  if (step >= runSteps)
    return true;
  for (const auto &c : cases) {
    if (c->done)
      continue;
    if (c->recordsAfter(step) || c->snapshotsAfter(step) || step >= c->totalSteps)
      return true;
  }
  return false;
}

/// The engine's step; an unstable integration fails every running case (on several ranks it
/// ends every rank at once, since it was found on this rank's particles alone).
bool stepEngine(Simulation &sim, CaseList &cases, double dt, const Comm &comm, bool driftAhead, bool forcesAhead) {
  try {
    sim.step(driftAhead, forcesAhead);
    return true;
  } catch (const UnstableRun &e) {
    if (comm.distributed()) {
      std::cerr << "icedem: run stopped: (rank " << comm.rank() << ") " << e.what() << "\n" << std::flush;
      comm.abort(kExitUnstable);
    }
    for (auto &c : cases)
      if (!c->done)
        c->failure = std::string(e.what()) + "; the time step " + std::to_string(dt) +
                     " s is likely too large for the stiffness, or the input is degenerate";
    return false;
  }
}

} // namespace

StepLoopOutcome stepCases(Simulation &sim, CaseList &cases, const SimParams &params, const RunOptions &options,
                          const Comm &comm, const InjectedFault &fault, Clock::time_point processStart, bool restart,
                          const std::function<void(double)> &checkpoint) {
  StepLoopOutcome out;
  out.firstStep = sim.steps();
  const bool batch = cases.size() > 1, writer = comm.root();
  long long runSteps = 0;
  for (auto &c : cases)
    runSteps = std::max(runSteps, c->totalSteps);
  Progress progress(cases[0]->config.run.progressInterval, options.quiet || !writer);
  const auto start = Clock::now();
  if (!restart)
    for (auto &c : cases)
      recordCase(*c, sim, sim.diagnostics(c->firstParticle, c->idEnd()));
  StopSignals signals;
  const double checkpointEvery = cases[0]->config.run.checkpointInterval;
  double lastCheckpoint = 0.0, active = activeParticles(cases);
  const bool doneAtStart = allDone(cases);
  // Stop, checkpoint and progress line, decided before a step and acted on after it: the step
  // before a stop or a checkpoint then leaves the state whole (no drift fused into it).
  double control[3] = {0.0, 0.0, 0.0};
  while (sim.steps() < runSteps && !doneAtStart) {
    if (control[0] > 0.0) {
      out.interrupted = out.stop = true;
      break;
    }
    if (control[1] > 0.0) {
      checkpoint(secondsSince(start));
      lastCheckpoint = secondsSince(start);
    }
    // One reduction of three numbers per step on several ranks, none on one.
    const double wall = secondsSince(start);
    control[0] =
        stopRequested() || (options.wallLimit > 0 && secondsSince(processStart) >= options.wallLimit) ? 1.0 : 0.0;
    control[1] = checkpointEvery > 0 && wall - lastCheckpoint >= checkpointEvery ? 1.0 : 0.0;
    control[2] = progress.due(wall) ? 1.0 : 0.0;
    comm.sumAndMax(control, 0, 3);
    if (fault.atStep(comm.rank(), sim.steps()))
      throw std::runtime_error("ICEDEM_TEST_FAULT: a fault injected before step " + std::to_string(sim.steps()) +
                               " on rank " + std::to_string(comm.rank()));
    const bool driftAhead = control[0] == 0.0 && control[1] == 0.0 && !stateReadAfter(cases, sim.steps() + 1, runSteps);
    // The next step's bonds may be launched ahead unless the progress line counts them after this one.
    const bool forcesAhead = driftAhead && control[2] == 0.0;
    if (!stepEngine(sim, cases, params.dt, comm, driftAhead, forcesAhead)) {
      out.stop = true;
      break;
    }
    out.particleSteps += active;
    std::vector<CaseRun *> snapshotsDue;
    for (auto &c : cases) {
      if (c->done)
        continue;
      out.stop = afterStep(*c, sim, params.dt, snapshotsDue) || out.stop;
      if (c->done && batch) {
        sim.freeze(c->firstParticle, c->idEnd()); // the other cases go on without its work
        active = activeParticles(cases);
      }
    }
    writeSnapshots(sim, snapshotsDue, writer);
    if (allDone(cases) || out.stop)
      break;
    if (control[2] > 0.0) {
      const double now = secondsSince(start);
      const long long bonds = sim.intactBonds();
      if (writer)
        progress.print(now, sim.time(), double(runSteps) * params.dt, out.firstStep, sim.steps(), runSteps,
                       out.particleSteps / std::max(now, 1e-9), bonds, sim.bondCountInitial());
    }
  }
  Kokkos::fence();
  out.wall = secondsSince(start);
  progress.finish();
  return out;
}

} // namespace icedem
