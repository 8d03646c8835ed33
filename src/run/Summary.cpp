// A case's summary.json.
#include "Summary.hpp"
#include "../analysis/Iso19906.hpp"
#include "../io/TextFile.hpp"
#include "../physics/IceMaterial.hpp"
#include "Backend.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>

namespace icedem {

double relativeIceSpeed(const CaseConfig &c) {
  const double ice = c.plate.drivenEdges.empty() ? 0.0 : c.plate.driveVelocity[0];
  const double body = c.structure.motion == "towed" ? c.structure.velocity[0] : 0.0;
  return std::fabs(ice - body);
}

double breakingSmoothing(const CaseConfig &c) {
  const double v = relativeIceSpeed(c);
  return v > 0.0 ? c.ice.diameter / v : 0.0;
}

void addLoadStatistics(JsonObject &summary, const LoadStatistics &s, const std::string &suffix, double iceSpeed) {
  summary.add("F0_N" + suffix, s.F0)
      .add("Fb_N" + suffix, s.Fb)
      .add("Fc_N" + suffix, s.Fc)
      .add("mean_N" + suffix, s.mean)
      .add("std_N" + suffix, s.std)
      .add("frequency_Hz" + suffix, s.frequencySpectrum)
      .add("frequency_peaks_Hz" + suffix, s.frequencyPeaks)
      .add("breaking_peaks" + suffix, s.breakingPeaks)
      .add("load_sign" + suffix, s.sign)
      .add("analysis_smoothing_s" + suffix, s.smoothing);
  if (iceSpeed > 0.0) {
    const BreakingLengthStatistics b = breakingLengths(s, iceSpeed);
    summary.add("breaking_length_mean_m" + suffix, b.mean)
        .add("breaking_length_std_m" + suffix, b.std)
        .add("breaking_length_min_m" + suffix, b.min)
        .add("breaking_length_median_m" + suffix, b.median)
        .add("breaking_length_max_m" + suffix, b.max)
        .add("breaking_lengths_m" + suffix, b.lengths);
  }
}

namespace {

/// The figures every case of the run shares: backend, engine counters, speed, memory, kernels.
struct RunFigures {
  double wallTime = 0.0, rate = 0.0, stateBytesPerParticle = 0.0, deviceBytesInUse = -1.0;
  JsonObject kernels;
  std::vector<JsonObject> segments;
  std::string batchNames;
};

RunFigures runFigures(const CaseList &cases, const Simulation &sim, const StepLoopOutcome &loop, double wallBefore,
                      const std::vector<RunSegment> &segments, const Comm &comm) {
  RunFigures r;
  for (const RunSegment &g : segments)
    r.segments.push_back(JsonObject()
                             .add("backend", g.backend)
                             .add("threads", g.threads)
                             .add("ranks", g.ranks)
                             .add("first_step", g.firstStep)
                             .add("last_step", g.lastStep)
                             .add("wall_time_s", g.wall));
  for (const auto &[label, seconds] : sim.timers().seconds())
    r.kernels.add(label, seconds);
  r.wallTime = wallBefore + loop.wall;
  r.rate = loop.particleSteps / std::max(loop.wall, 1e-12);
  // The simulation's own arrays per particle (every rank's share, ghosts included), and on a GPU
  // what the device has in use, the CUDA context included (-1 where unknown).
  r.stateBytesPerParticle = comm.sum(double(sim.stateBytes())) / double(sim.particleCount());
  const double inUse = comm.sum(double(Simulation::deviceBytesInUse()));
  r.deviceBytesInUse = inUse < 0 ? -1.0 : inUse;
  if (cases.size() > 1)
    for (size_t k = 0; k < cases.size(); ++k)
      r.batchNames += (k ? ", " : "") + cases[k]->casePath;
  return r;
}

void addStructureLoads(JsonObject &summary, const CaseRun &c) {
  const double v = relativeIceSpeed(c.config), tau = breakingSmoothing(c.config);
  summary.add("ice_speed_m_per_s", v)
      .add("load_record_s", c.config.run.recordInterval)
      .add("Fx_step_max_N", c.stepMaxForce[0])
      .add("Fz_step_max_N", c.stepMaxForce[1]);
  addLoadStatistics(summary, analyzeLoad(c.seriesT, c.seriesFx, tau), "", v);
  addLoadStatistics(summary, analyzeLoad(c.seriesT, c.seriesFz, tau), "_z", v);
  addLoadStatistics(summary, analyzeLoad(c.seriesT, c.seriesSx, tau), "_support", v);
  addIsoActions(summary, c.config); // the standard's actions on the same ice and cone, beside the DEM's
  if (!c.jacket())
    return;
  // A jacket: the statistics above are of the whole structure (the sum of its legs' loads); each
  // leg's own follow (the ISO actions are those of one leg's cone).
  JsonObject legs;
  for (size_t k = 0; k < c.legWalls.size(); ++k) {
    JsonObject leg;
    const StructureConfig &sc = c.config.structure;
    leg.add("offset_m", std::vector<double>{sc.legX[k], sc.legY[k]})
        .add("Fx_step_max_N", c.legStepMaxForce[k][0])
        .add("Fz_step_max_N", c.legStepMaxForce[k][1]);
    addLoadStatistics(leg, analyzeLoad(c.seriesT, c.legSeriesFx[k], tau), "", v);
    addLoadStatistics(leg, analyzeLoad(c.seriesT, c.legSeriesFz[k], tau), "_z", v);
    legs.add(c.scene.wallNames[c.legWalls[k] - c.firstWall], leg);
  }
  summary.add("legs_coupling", c.config.structure.coupling).add("legs", legs);
}

void addBendingResult(JsonObject &summary, const CaseRun &c) {
  const BendingResult br = c.bendingTest->result();
  summary.add("beam_failed", br.failed)
      .add("peak_force_N", br.peakForce)
      .add("displacement_at_peak_m", br.displacementAtPeak)
      .add("flexural_strength_Pa", br.strength)
      .add("elastic_slope_N_per_m", br.slope)
      .add("section_width_m", c.scene.beamExtents.y)
      .add("section_height_m", c.scene.beamExtents.z)
      .add("span_m", c.config.bending.span)
      .add("bond_sigma_b_Pa", c.params.bond.sigmaB)
      .add("diameter_m", c.config.ice.diameter)
      .add("packing", c.config.beam.packing);
  if (c.config.bond.salinity >= 0)
    summary.add("salinity_ppt", c.config.bond.salinity)
        .add("temperature_C", c.config.bond.temperature)
        .add("brine_volume", brineVolumeFraction(c.config.bond.salinity, c.config.bond.temperature));
}

JsonObject caseSummary(const CaseRun &c, const Simulation &sim, const StepLoopOutcome &loop, const RunFigures &run,
                       const fs::path &root, const Comm &comm) {
  std::string status = "completed", message = c.failure;
  if (!c.failure.empty())
    status = "unstable";
  else if (loop.interrupted && !c.done) {
    status = "interrupted";
    message = "stopped (a signal or --wall-limit) at step " + std::to_string(sim.steps()) +
              "; continue with icedem run --restart " + root.string();
  } else if (loop.stop && !c.done) {
    status = "stopped";
    message = "another case of the batch went unstable";
  }
  JsonObject walls, spheres;
  for (int k = 0; k < c.nWalls(); ++k)
    walls.add(c.scene.wallNames[k] + "_peak_force_N", c.peakWallForce[k]);
  for (int k = 0; k < c.nSpheres(); ++k)
    spheres.add("sphere" + std::to_string(k) + "_peak_contact_force_N", c.peakSphereForce[k]);
  const long long steps = c.done ? std::min(c.stepsDone, c.totalSteps) : sim.steps();
  const double dt = sim.params().dt;
  // The kernels' forms the run took (none changes the result; they tell timings apart).
  const SimParams &sp = sim.params();
  const bool fused = sim.kernelItems() == KernelItems::Fused;
  JsonObject kernels;
  kernels.add("items", kernelItemsName(sim.kernelItems()))
      .add("closing", closingItemsName(resolveClosingItems(sim.closingItems())))
      .add("drift", sp.fusedDrift ? "fused" : "separate")
      .add("forces_ahead", sp.forcesAhead && fused && comm.size() == 1)
      .add("folded_close", sim.foldsClosing());
  JsonObject summary;
  summary.add("status", status)
      .add("message", message)
      .add("case", c.casePath)
      .add("title", c.config.title)
      .add("backend", backendName())
      .add("threads", backendThreads())
      .add("state_precision", std::string(kStatePrecision))
      .add("ranks", comm.size())
      .add("particles", c.nParticles)
      .add("bonds_initial", (long long)c.scene.bonds.size())
      .add("bonds_intact", sim.intactBonds(c.firstParticle, c.idEnd()))
      .add("steps", steps)
      .add("dt_s", dt)
      .add("simulated_time_s", double(steps) * dt)
      .add("wall_time_s", run.wallTime)
      .add("particle_steps_per_s", run.rate)
      .add("segments", run.segments)
      .add("contact_rebuilds", sim.contactRebuilds())
      .add("sorts", sim.sorts())
      .add("state_bytes_per_particle", run.stateBytesPerParticle)
      .add("device_bytes_in_use", run.deviceBytesInUse)
      .add("walls", walls)
      .add("spheres", spheres)
      .add("kernels", kernels)
      .add("kernel_seconds", run.kernels);
  if (!run.batchNames.empty())
    summary.add("batch_cases", run.batchNames).add("batch_particles", sim.particleCount());
  if (c.hasStructure())
    addStructureLoads(summary, c);
  if (c.config.bending.present)
    addBendingResult(summary, c);
  return summary;
}

} // namespace

int writeSummaries(CaseList &cases, const Simulation &sim, const StepLoopOutcome &loop, double wallBefore,
                   const std::vector<RunSegment> &segments, const fs::path &root, const Comm &comm) {
  const bool writer = comm.root();
  const RunFigures run = runFigures(cases, sim, loop, wallBefore, segments, comm);
  int status = kExitOk;
  for (auto &c : cases) {
    c->loads.close();
    if (c->loadsH5)
      c->loadsH5->flush();
    const JsonObject summary = caseSummary(*c, sim, loop, run, root, comm);
    if (writer)
      writeTextAtomically((c->out / "summary.json").string(), summary.str() + "\n");
    if (!c->failure.empty()) {
      if (writer)
        std::cerr << "icedem: run stopped: " << c->failure << "\n"
                  << "icedem: what was written so far is in " << c->out << "\n";
      status = kExitUnstable;
    }
  }
  if (status == kExitOk && loop.interrupted) {
    if (writer)
      std::cerr << "icedem: interrupted at step " << sim.steps() << " (t = " << sim.time()
                << " s); checkpoint written; continue with: icedem run --restart " << root.string() << "\n";
    status = kExitInterrupted;
  }
  return status;
}

} // namespace icedem
