// `icedem bench`: throughput of the engine on a bonded sheet that the HSVA cone is breaking, over
// sheet sizes, with device memory per particle, a traffic model and the time of every labelled
// kernel; small sheets can be batched (several side by side in one engine).
#include "../config/CaseConfig.hpp"
#include "../run/Batch.hpp"
#include "../sim/MemoryWatch.hpp"
#include "../sim/Simulation.hpp"
#include "../sim/StructureCoupling.hpp"
#include "Commands.hpp"
#include "KokkosSession.hpp"
#include "../parallel/Comm.hpp"

#include <Kokkos_Core.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

namespace icedem {
namespace fs = std::filesystem;

namespace {

/// A CSV field in double quotes (a label may hold commas), inner quotes doubled.
std::string csvQuoted(const std::string &text) {
  std::string out = "\"";
  for (char c : text)
    out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

/// Bytes that one step must move per particle, counted kernel by kernel (FP64 particle state, the
/// incremental bond and contact state in StateReal, each array element read or written once;
/// partner reads assumed to hit the cache, which a sorted sheet mostly does): a lower bound of the
/// traffic, so the bandwidth it gives is an effective one. Each bond is evaluated once (from its
/// lower-id particle: half the intact rows) and writes its force and torque into both rows, and its
/// state into both rows too, or on one rank (`turns`) into the lower-id row alone, found through
/// the mirror slot; the contact kernel sums the rows. Fused (KernelItems::Fused): every intact row
/// is evaluated from its own particle and writes only its own state, and no bond forces go through
/// memory; in turns (`turns`, one rank: BondTurn) both ends read the state from one row and one of
/// them writes the other, so a bond's state is read and written once a step, and each slot reads
/// its mirror slot. A candidate without an intact bond reads its history, and writes it only while
/// it touches (`touching`: the mean number of such candidates a particle; one apart keeps its
/// zero). With the wall list (ClosingItems::WallList) a particle reads its list entry instead of
/// its wall histories; the listed particles' wall work is left out (a small fraction of a sheet).
/// With the next bonds and contacts launched ahead (`ahead`) the closing kernel does not write f
/// and t back; folded (`folds`: FoldedMotion) the bond and contact kernel closes the particles
/// without a wall entry itself (their xRef and entry read, x v w written to the folded buffers),
/// and the closing kernel takes only the listed ones (left out as above).
double trafficBytesPerParticle(double bondSlots, double intactBondsPerParticle, double candidates, double touching,
                               int walls, bool fused, bool turns, ClosingItems closingForm, bool fusedDrift, bool ahead,
                               bool folds) {
  constexpr double R = sizeof(StateReal);
  const double bondState = 7 * R; // shear, bending, twist
  // The drift's own kernel, or, fused into the closing kernel, the position it stores there.
  const double drift = fusedDrift ? 24 : 5 * 24 + 2 * 8 + 4 + 3 * 24; // x v w f t m I flags; x v w
  const double own = 3 * 24 + 3 * 8 + 4;                              // own x v w r m I id
  const double rows = bondSlots * (4 + 1);                            // partner, intact of every slot
  const double turn = turns ? 1 + bondState : 2 * bondState; // per slot: mirror, half a read and a write; or both
  const double bonds = fused   ? own + rows + intactBondsPerParticle * (8 + turn) // rest length, state
                       : turns ? own + rows +
                                     0.5 * intactBondsPerParticle *
                                         (8 + 1 + bondState // rest length, mirror, state read
                                          + bondState       // state into the lower-id row
                                          + 2 * 48)         // force and torque into both rows
                               : own + rows +
                                     0.5 * intactBondsPerParticle *
                                         (8 + bondState   // rest length, state read
                                          + 2 * bondState // state into both rows
                                          + 2 * 48);      // force and torque into both rows
  // A candidate joined by an intact bond has no history to read or write (it is zero).
  const double unbonded = candidates > intactBondsPerParticle ? candidates - intactBondsPerParticle : 0.0;
  const double contacts = 4 + candidates * 4 + (unbonded + touching) * 3 * R   // count; partner; history r, w
                          + (fused ? 0.0 : rows + intactBondsPerParticle * 48) // the rows' force and torque
                          + 2 * 24;                                            // f t
  const double wallState = closingForm == ClosingItems::WallList ? 4.0 : walls * 2 * 3 * R; // entry; or histories
  const double closing = 5 * 24 + 3 * 8 + 2 * 4 + 24 + (ahead ? 2 : 4) * 24 + wallState;    // state, xRef; (f t) v w
  if (folds)
    return bonds + contacts + 24 + 4 + 3 * 24; // xRef, entry; x v w into the folded buffers
  return drift + bonds + contacts + closing;
}

std::vector<long long> parseSizes(const std::string &text) {
  std::vector<long long> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty())
      out.push_back((long long)std::llround(std::stod(item)));
  return out;
}

} // namespace

int benchMain(const BenchOptions &o, const char *argv0) {
  std::vector<long long> sizes;
  try {
    sizes = parseSizes(o.sizes);
  } catch (const std::exception &) {
    std::cerr << "icedem: error: --particles " << o.sizes << ": expected numbers separated by commas\n";
    return kExitBadInput;
  }
  if (sizes.empty() || o.batch < 1 || o.batch > kMaxWalls || o.steps < 10) {
    std::cerr << "icedem: error: bench needs sizes, --batch in [1, " << kMaxWalls << "] and --steps >= 10\n";
    return kExitBadInput;
  }
  if (!fs::exists(o.casePath)) {
    std::cerr << "icedem: error: " << o.casePath << ": case file not found\n";
    return kExitBadInput;
  }
  KokkosSession kokkos(o.threads, argv0);
  int status = kExitOk;
  {
    // Under mpirun the sheet is split over the ranks (one slab each); rank 0 writes.
    const Comm &comm = Comm::world();
    const bool writer = comm.root();
    const fs::path csv = fs::path(o.outDir) / "bench.csv";
    std::ofstream out;
    if (writer) {
      fs::create_directories(o.outDir);
      const bool fresh = !fs::exists(csv);
      out.open(csv, std::ios::app);
      if (fresh)
        out << "label,backend,threads,batch,particles,bonds,steps,seconds,particle_steps_per_s,bond_steps_per_s,"
               "state_bytes_per_particle,device_bytes_per_particle,traffic_bytes_per_particle_step,effective_GB_per_s,"
               "us_per_step,kernel_us_per_step,ranks,held_bytes_per_particle,peak_bytes_per_particle,sorts,"
               "state_precision,rebuild_us,rebuild_kernel_us\n";
    }
    const std::string backend = Kokkos::DefaultExecutionSpace::name();
    const int threads = Kokkos::DefaultExecutionSpace::concurrency();
    if (writer)
      std::printf("%-8s %5s %4s %10s %10s %8s %11s %11s %9s %9s %9s %8s %10s\n", "backend", "ranks", "K", "particles",
                  "bonds", "steps", "p-steps/s", "b-steps/s", "B/part", "peak B", "GB/s", "us/step", "rebuild us");
    for (long long target : sizes) {
      // The HSVA sheet (D = 32 mm, hexagonal) of about target / batch particles, 3.5 : 2.8 like
      // the tank's, the cone 0.5 mm clear of its x+ edge and towed into it at 0.38 m/s.
      const double D = 0.032, perCase = double(target) / double(o.batch);
      const double L = std::sqrt(perCase * 0.8660254 * D * D / 0.8), W = 0.8 * L;
      std::vector<std::string> sets = o.sets;
      auto num = [](double v) {
        std::ostringstream s;
        s.precision(12);
        s << v;
        return s.str();
      };
      // The hexagonal lattice whatever the case's: the sheet's size and the cone's 0.5 mm
      // clearance are laid out for it, and the throughput figures are of this sheet.
      sets.insert(sets.end(), {"plate.packing=\"hex\"", "plate.length=" + num(L), "plate.width=" + num(W),
                               "structure.position=[" + num(L + 0.3295) + "," + num(0.5 * W) + ",0.0]",
                               "run.snapshot_interval=0", "run.checkpoint_interval=0"});
      // The cases as a run places them: side by side, each with its structure on its spring.
      CaseList cases;
      Scene merged;
      SimParams params;
      try {
        for (int k = 0; k < o.batch; ++k) {
          cases.push_back(std::make_unique<CaseRun>());
          cases.back()->config = loadCase(o.casePath, sets);
          cases.back()->casePath = o.casePath;
        }
        placeCases(cases, merged, params);
      } catch (const ConfigError &e) {
        std::cerr << "icedem: error: " << e.what() << "\n";
        status = kExitBadInput;
        break;
      }
      for (auto &c : cases)
        attachStructure(*c, params.dt);
      params.kernelItems = kernelItemsNamed(o.items);
      params.closingItems = closingItemsNamed(o.closing);
      params.fusedDrift = o.drift == "fused";
      params.forcesAhead = forcesAheadNamed(o.ahead);
      params.foldedCloseFrom = foldedCloseFromNamed(o.fold);
      const long long before = Simulation::deviceBytesInUse();
      Simulation sim(params, merged);
      // Every step with the next drift fused (where --drift allows it), and but for the last of
      // a loop with the next bonds and contacts launched ahead (where --ahead allows it): nothing
      // reads the state between the steps.
      auto step = [&](bool last) {
        sim.step(true, !last);
        for (auto &c : cases)
          if (c->hasStructure())
            advanceStructure(sim, c->legWalls, *c->structure, c->towing);
      };
      // Warm-up: the cone reaches the ice (0.5 mm at 0.38 m/s: about 420 steps) and the first
      // sort and list rebuilds are done.
      for (int s = 0; s < o.warmup; ++s)
        step(s + 1 == o.warmup);
      Kokkos::fence();
      const auto t0 = std::chrono::steady_clock::now();
      for (int s = 0; s < o.steps; ++s)
        step(s + 1 == o.steps);
      Kokkos::fence();
      const double seconds = comm.max(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      const long long used = Simulation::deviceBytesInUse();
      // The most the engine holds: one sort and contact-list rebuild, as a run does whenever its
      // particles have moved half the skin, watched through Kokkos' allocation events (a sort
      // and a rebuild hold some arrays twice for a moment). The watch is on for this alone, so
      // the timed steps pass no profiling hook. On one rank only: on several, a rebuild goes
      // with a migration, and there is no sort.
      const double stateBefore = double(sim.stateBytes());
      double heldBytes = stateBefore, peakBytes = stateBefore;
      long long sorts = 0;
      if (comm.size() == 1) {
        MemoryWatch watch;
        const long long sortsBefore = sim.sorts();
        sim.rebuildContacts(true);
        sorts = sim.sorts() - sortsBefore;
        heldBytes = stateBefore + double(watch.inUse());
        peakBytes = stateBefore + double(watch.peak());
      }
      // Kernel times: a shorter pass with a fence after each kernel (slower on a GPU; kept apart).
      const int timed = std::max(10, o.steps / 5);
      sim.timers().enabled = true;
      for (int s = 0; s < timed; ++s)
        step(s + 1 == timed);
      // Rebuilds happen now and then (when the particles have moved half the skin): their share is
      // in the total, not per step; they are timed apart below.
      const std::set<std::string> rebuildLabels = {"icedem::bounds", "icedem::cell_list", "icedem::sort_permute",
                                                   "icedem::sort_by_cell", "icedem::contact_candidates"};
      std::ostringstream kernels;
      bool first = true;
      for (const auto &[label, secs] : sim.timers().seconds()) {
        if (rebuildLabels.count(label))
          continue;
        kernels << (first ? "" : " ") << label.substr(8) << "=" << 1e6 * secs / timed;
        first = false;
      }
      // A sort and contact-list rebuild as a run does them, timed over several in a row, with the
      // parts the kernel timers see. On one rank only (on several a rebuild goes with a
      // migration): NaN there.
      const int rebuildsTimed = comm.size() == 1 ? 10 : 0;
      const std::map<std::string, double> timersBefore = sim.timers().seconds();
      Kokkos::fence();
      const auto r0 = std::chrono::steady_clock::now();
      for (int r = 0; r < rebuildsTimed; ++r)
        sim.rebuildContacts(true);
      Kokkos::fence();
      const double rebuildUs =
          rebuildsTimed > 0
              ? 1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count() / rebuildsTimed
              : std::nan("");
      std::ostringstream rebuildParts;
      first = true;
      for (const auto &[label, secs] : sim.timers().seconds()) {
        if (!rebuildLabels.count(label) || rebuildsTimed == 0)
          continue;
        const auto was = timersBefore.find(label);
        const double spent = secs - (was == timersBefore.end() ? 0.0 : was->second);
        rebuildParts << (first ? "" : " ") << label.substr(8) << "=" << 1e6 * spent / rebuildsTimed;
        first = false;
      }
      sim.timers().enabled = false;
      const double n = sim.particleCount();
      const double bonds = double(sim.intactBonds());
      const double pps = n * o.steps / seconds, bps = bonds * o.steps / seconds;
      const double traffic = trafficBytesPerParticle(
          sim.bondCapacity(), 2.0 * bonds / n, sim.meanContactCandidates(), sim.meanTouchingCandidates(), o.batch,
          sim.kernelItems() == KernelItems::Fused, sim.takesBondTurns() || sim.writesLowerBondRows(),
          resolveClosingItems(sim.closingItems()), params.fusedDrift, sim.launchesForcesAhead(), sim.foldsClosing());
      const double stateB = comm.sum(double(sim.stateBytes())) / n; // every rank's share, ghosts included
      const double deviceB = before >= 0 && used >= 0 ? comm.sum(double(used - before)) / n : stateB;
      const double gbps = traffic * pps / 1e9;
      // Under MPI every rank holds its own share: the sums over ranks per particle.
      const double heldB = comm.sum(heldBytes) / n, peakB = comm.sum(peakBytes) / n;
      if (!writer)
        continue;
      std::printf("%-8s %5d %4d %10.0f %10.0f %8d %11.3g %11.3g %9.0f %9.0f %9.1f %8.1f %10.1f\n", backend.c_str(),
                  comm.size(), o.batch, n, bonds, o.steps, pps, bps, deviceB, peakB, gbps, 1e6 * seconds / o.steps,
                  rebuildUs);
      std::fflush(stdout);
      out << csvQuoted(o.label) << "," << backend << "," << threads << "," << o.batch << "," << n << "," << bonds << ","
          << o.steps << "," << seconds << "," << pps << "," << bps << "," << stateB << "," << deviceB << "," << traffic
          << "," << gbps << "," << 1e6 * seconds / o.steps << "," << kernels.str() << "," << comm.size() << "," << heldB
          << "," << peakB << "," << sorts << "," << kStatePrecision << "," << rebuildUs << "," << rebuildParts.str()
          << "\n";
      out.flush();
    }
  }
  return status;
}

} // namespace icedem
