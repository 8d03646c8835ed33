// A run's checkpoint: the engine's state and every case's own.
#include "RunCheckpoint.hpp"
#include "Backend.hpp"

#include <Eigen/Dense>

#include <stdexcept>
#include <string>

namespace icedem {

namespace {

/// The segments as flat entries: run/segment_backends (names apart by spaces),
/// run/segment_threads_ranks and run/segment_steps (pairs), run/segment_wall_s.
void putSegments(CheckpointData &cp, const std::vector<RunSegment> &segments) {
  std::string names;
  std::vector<long long> threadsRanks, steps;
  std::vector<double> walls;
  for (const RunSegment &g : segments) {
    names += (names.empty() ? "" : " ") + g.backend;
    threadsRanks.insert(threadsRanks.end(), {g.threads, g.ranks});
    steps.insert(steps.end(), {g.firstStep, g.lastStep});
    walls.push_back(g.wall);
  }
  cp.strings["run/segment_backends"] = names;
  cp.ints["run/segment_threads_ranks"] = threadsRanks;
  cp.ints["run/segment_steps"] = steps;
  cp.doubles["run/segment_wall_s"] = walls;
}

std::vector<RunSegment> takeSegments(const CheckpointData &cp) {
  std::vector<RunSegment> segments;
  if (!cp.doubles.count("run/segment_wall_s")) // (absent from earlier checkpoints)
    return segments;
  const auto &walls = cp.d("run/segment_wall_s");
  const auto &threadsRanks = cp.i("run/segment_threads_ranks");
  const auto &steps = cp.i("run/segment_steps");
  std::vector<std::string> names;
  std::string name;
  for (char ch : cp.s("run/segment_backends") + " ")
    if (ch != ' ')
      name += ch;
    else if (!name.empty()) {
      names.push_back(name);
      name.clear();
    }
  const size_t n = walls.size();
  if (names.size() != n || threadsRanks.size() != 2 * n || steps.size() != 2 * n)
    throw std::runtime_error("the run's segments disagree in number (" + std::to_string(n) + " wall times, " +
                             std::to_string(names.size()) + " backends, " + std::to_string(steps.size()) +
                             " step bounds)");
  for (size_t k = 0; k < n; ++k) {
    RunSegment g{names[k],     int(threadsRanks[2 * k]), int(threadsRanks[2 * k + 1]),
                 steps[2 * k], steps[2 * k + 1],         walls[k]};
    if (g.lastStep < g.firstStep || (k > 0 && g.firstStep != segments.back().lastStep))
      throw std::runtime_error("the run's segment " + std::to_string(k) + " does not follow the one before");
    segments.push_back(g);
  }
  return segments;
}

} // namespace

void saveRun(const Simulation &sim, const std::vector<std::unique_ptr<CaseRun>> &cases, double wallTime,
             const std::vector<RunSegment> &segments, bool writer, const fs::path &root) {
  CheckpointData cp;
  cp.strings["run/format"] = kCheckpointFormat;
  cp.strings["run/backend"] = backendName();
  cp.doubles["run/wall_time_s"] = {wallTime};
  putSegments(cp, segments);
  cp.ints["run/cases"] = {(long long)cases.size()};
  sim.saveState(cp, "engine");
  for (size_t k = 0; k < cases.size(); ++k) {
    const CaseRun &c = *cases[k];
    const std::string key = "case" + std::to_string(k) + "/";
    cp.strings[key + "folder"] = c.relDir.string();
    cp.strings[key + "case"] = c.casePath;
    auto put = [&](const std::string &name, const Eigen::VectorXd &v) {
      cp.doubles[key + name] = std::vector<double>(v.data(), v.data() + v.size());
    };
    put("structure_q", c.structure->q());
    put("structure_v", c.structure->qdot());
    put("structure_a", c.structure->qddot());
    cp.doubles[key + "peak_wall_force"] = c.peakWallForce;
    cp.doubles[key + "step_max_force"] = c.stepMaxForce;
    if (c.jacket()) { // each leg's |Fx|, |Fz| maxima in turn
      std::vector<double> legs;
      for (const auto &m : c.legStepMaxForce)
        legs.insert(legs.end(), m.begin(), m.end());
      cp.doubles[key + "leg_step_max_force"] = legs;
    }
    cp.doubles[key + "peak_sphere_force"] = c.peakSphereForce;
    cp.doubles[key + "wall_force_sum"] = c.wallForceSum;
    cp.ints[key + "wall_force_steps"] = {c.wallForceSteps};
    cp.ints[key + "steps_done"] = {c.stepsDone};
    if (c.loadsH5)
      c.loadsH5->flush();
  }
  for (auto &c : cases) {
    c->loads.flush();
    if (c->loads.is_open() && c->loads.bad())
      throw std::runtime_error("cannot write " + (c->out / "loads.csv").string() +
                               " (disk full, or the file larger than allowed?); the last checkpoint is kept");
  }
  if (writer)
    writeCheckpoint((root / "checkpoint.h5").string(), cp);
}

RunHistory restoreRun(Simulation &sim, const CheckpointData &checkpoint, std::vector<std::unique_ptr<CaseRun>> &cases,
                      bool batch) {
  sim.loadState(checkpoint, "engine");
  for (size_t k = 0; k < cases.size(); ++k) {
    CaseRun &c = *cases[k];
    const std::string key = "case" + std::to_string(k) + "/";
    // Every case entry of the size this case has (a damaged file is refused, not indexed).
    auto sized = [&](const std::string &name, size_t n) -> const std::vector<double> & {
      const auto &v = checkpoint.d(key + name);
      if (v.size() != n)
        throw std::runtime_error("checkpoint entry " + key + name + " has " + std::to_string(v.size()) +
                                 " values, expected " + std::to_string(n));
      return v;
    };
    const size_t dof = size_t(c.structure->q().size());
    auto vec = [&](const std::string &name) {
      const auto &v = sized(name, dof);
      return Eigen::Map<const Eigen::VectorXd>(v.data(), Eigen::Index(v.size())).eval();
    };
    c.structure->restore(vec("structure_q"), vec("structure_v"), vec("structure_a"));
    c.peakWallForce = sized("peak_wall_force", size_t(c.nWalls()));
    if (checkpoint.doubles.count(key + "step_max_force")) // (absent from earlier checkpoints)
      c.stepMaxForce = sized("step_max_force", 2);
    if (c.jacket()) {
      const auto &legs = sized("leg_step_max_force", 2 * c.legWalls.size());
      for (size_t l = 0; l < c.legWalls.size(); ++l)
        c.legStepMaxForce[l] = {legs[2 * l], legs[2 * l + 1]};
    }
    c.peakSphereForce = sized("peak_sphere_force", size_t(c.nSpheres()));
    c.wallForceSum = sized("wall_force_sum", size_t(3 * c.nWalls()));
    c.wallForceSteps = checkpoint.integer(key + "wall_force_steps");
    c.stepsDone = checkpoint.integer(key + "steps_done");
    c.done = c.stepsDone >= c.totalSteps || (c.config.bending.present && c.bendingTest->failed());
    if (c.done && batch)
      sim.freeze(c.firstParticle, c.idEnd()); // (a checkpoint of an earlier version holds it unfrozen)
  }
  RunHistory history{checkpoint.scalar("run/wall_time_s"), takeSegments(checkpoint)};
  if (!history.segments.empty() && history.segments.back().lastStep != sim.steps())
    throw std::runtime_error("the run's last segment ends at step " + std::to_string(history.segments.back().lastStep) +
                             ", the engine's state at step " + std::to_string(sim.steps()));
  return history;
}

} // namespace icedem
