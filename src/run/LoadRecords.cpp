// The columns and rows of a case's load records.
#include "LoadRecords.hpp"

#include <algorithm>
#include <cmath>

namespace icedem {

void defineRecordColumns(CaseRun &c) {
  c.columns = {
      {"time_s", "s"}, {"step", "1"}, {"kinetic_energy_J", "J"}, {"max_speed_m_per_s", "m/s"}, {"bonds_intact", "1"}};
  for (const auto &name : c.scene.wallNames)
    for (const char *q : {"_Fx_N", "_Fy_N", "_Fz_N"})
      c.columns.push_back({name + q, "N"});
  if (c.hasStructure()) {
    if (c.jacket()) // the whole structure's load beside its legs'
      for (const char *q : {"_Fx_N", "_Fy_N", "_Fz_N"})
        c.columns.push_back({std::string("structure") + q, "N"});
    c.columns.push_back({"structure_support_Fx_N", "N"});
    c.columns.push_back({"structure_support_Fy_N", "N"});
    // Each leg's motion, under its wall's name (one leg: "structure").
    for (int leg : c.legWalls)
      for (const char *q : {"ux", "uy", "vx", "vy", "ax", "ay"})
        c.columns.push_back({c.scene.wallNames[leg - c.firstWall] + "_" + q +
                                 (q[0] == 'u'   ? "_m"
                                  : q[0] == 'v' ? "_m_per_s"
                                                : "_m_per_s2"),
                             q[0] == 'u'   ? "m"
                             : q[0] == 'v' ? "m/s"
                                           : "m/s^2"});
  }
  // Every [[sphere]] is probed: they are the last particles of the case's scene.
  for (int k = 0; k < c.nSpheres(); ++k)
    for (const char *q : {"x_m", "y_m", "z_m", "vx_m_per_s", "vy_m_per_s", "vz_m_per_s", "Fx_N", "Fy_N", "Fz_N"})
      c.columns.push_back({"sphere" + std::to_string(k) + "_" + q, q[0] == 'F' ? "N" : q[0] == 'v' ? "m/s" : "m"});
  if (c.config.bending.present)
    c.columns.push_back({"loader_displacement_m", "m"});
}

void accumulateWallForces(CaseRun &c, const Simulation &sim) {
  const double *wf = sim.wallForces().data() + 3 * c.firstWall;
  for (int k = 0; k < c.nWalls(); ++k) {
    for (int q = 0; q < 3; ++q)
      c.wallForceSum[3 * k + q] += wf[3 * k + q];
    c.peakWallForce[k] = std::max(c.peakWallForce[k], std::sqrt(wf[3 * k] * wf[3 * k] + wf[3 * k + 1] * wf[3 * k + 1] +
                                                                wf[3 * k + 2] * wf[3 * k + 2]));
  }
  if (c.hasStructure()) {
    double fx = 0.0, fz = 0.0;
    for (size_t k = 0; k < c.legWalls.size(); ++k) {
      const double *lf = sim.wallForces().data() + 3 * c.legWalls[k];
      fx += lf[0];
      fz += lf[2];
      c.legStepMaxForce[k][0] = std::max(c.legStepMaxForce[k][0], std::fabs(lf[0]));
      c.legStepMaxForce[k][1] = std::max(c.legStepMaxForce[k][1], std::fabs(lf[2]));
    }
    c.stepMaxForce[0] = std::max(c.stepMaxForce[0], std::fabs(fx));
    c.stepMaxForce[1] = std::max(c.stepMaxForce[1], std::fabs(fz));
  }
  ++c.wallForceSteps;
}

namespace {
/// The whole structure's load: the sum of its legs' (wf: the case's walls' forces, 3 a wall).
Vec3 structureLoad(const CaseRun &c, const std::vector<double> &wf) {
  Vec3 total{};
  for (int leg : c.legWalls) {
    const size_t k = size_t(3 * (leg - c.firstWall));
    total += Vec3{wf[k], wf[k + 1], wf[k + 2]};
  }
  return total;
}

/// The mean force on each of the case's walls since the previous record (the step's own force
/// before any step was summed); the sums start again.
std::vector<double> meanWallForces(CaseRun &c, const Simulation &sim) {
  std::vector<double> wf(sim.wallForces().begin() + 3 * c.firstWall,
                         sim.wallForces().begin() + 3 * (c.firstWall + c.nWalls()));
  if (c.wallForceSteps > 0)
    for (size_t q = 0; q < wf.size(); ++q)
      wf[q] = c.wallForceSum[q] / double(c.wallForceSteps);
  std::fill(c.wallForceSum.begin(), c.wallForceSum.end(), 0.0);
  c.wallForceSteps = 0;
  return wf;
}
} // namespace

void recordCase(CaseRun &c, Simulation &sim, const Diagnostics &d) {
  const long long intact = sim.intactBonds(c.firstParticle, c.idEnd());
  std::vector<double> row = {sim.time(), double(sim.steps()), d.kineticTranslation + d.kineticRotation, d.maxSpeed,
                             double(intact)};
  const std::vector<double> wf = meanWallForces(c, sim);
  row.insert(row.end(), wf.begin(), wf.end());
  if (c.hasStructure()) {
    const Vec3 total = structureLoad(c, wf);
    if (c.jacket()) {
      row.insert(row.end(), {total.x, total.y, total.z});
      for (size_t k = 0; k < c.legWalls.size(); ++k) {
        c.legSeriesFx[k].push_back(wf[3 * (c.legWalls[k] - c.firstWall)]);
        c.legSeriesFz[k].push_back(wf[3 * (c.legWalls[k] - c.firstWall) + 2]);
      }
    }
    const Eigen::Vector3d support = c.structure->supportForce();
    row.insert(row.end(), {support[0], support[1]});
    const Eigen::VectorXd u = c.structure->displacement(), v = c.structure->velocity(), a = c.structure->acceleration();
    for (size_t k = 0; k < c.legWalls.size(); ++k)
      row.insert(row.end(), {u[3 * k], u[3 * k + 1], v[3 * k], v[3 * k + 1], a[3 * k], a[3 * k + 1]});
    c.seriesT.push_back(sim.time());
    c.seriesFx.push_back(total.x);
    c.seriesFz.push_back(total.z);
    c.seriesSx.push_back(support[0]);
  }
  const int firstSphere = c.idEnd() - c.nSpheres();
  for (int k = 0; k < c.nSpheres(); ++k) {
    const Simulation::ProbeState ps = sim.probe(firstSphere + k);
    row.insert(row.end(), {ps.x.x, ps.x.y, ps.x.z, ps.v.x, ps.v.y, ps.v.z, ps.f.x, ps.f.y, ps.f.z});
    c.peakSphereForce[k] = std::max(c.peakSphereForce[k], norm(ps.f));
  }
  if (c.config.bending.present) {
    const double displacement = c.config.bending.speed * sim.time();
    row.push_back(displacement);
    const int k = c.loader - c.firstWall;
    c.bendingTest->add(displacement, wf[3 * k + 2], (long long)c.scene.bonds.size() - intact);
  }
  c.writeRow(row);
}

void replayRecord(CaseRun &c, const std::vector<double> &row) {
  auto named = [&](const std::string &name) {
    for (size_t k = 0; k < c.columns.size(); ++k)
      if (c.columns[k].name == name)
        return row.at(k);
    throw std::runtime_error("no load record column '" + name + "'");
  };
  // Wall k's force is in the columns after the five of time, step, energy, speed and bonds.
  auto wallForce = [&](int wall, int q) { return row.at(size_t(5 + 3 * (wall - c.firstWall) + q)); };
  if (c.hasStructure()) {
    std::vector<double> wf(size_t(3 * c.nWalls()));
    for (int q = 0; q < 3 * c.nWalls(); ++q)
      wf[size_t(q)] = row.at(size_t(5 + q));
    const Vec3 total = structureLoad(c, wf);
    for (size_t k = 0; k < c.legSeriesFx.size(); ++k) {
      c.legSeriesFx[k].push_back(wallForce(c.legWalls[k], 0));
      c.legSeriesFz[k].push_back(wallForce(c.legWalls[k], 2));
    }
    c.seriesT.push_back(row[0]);
    c.seriesFx.push_back(total.x);
    c.seriesFz.push_back(total.z);
    c.seriesSx.push_back(named("structure_support_Fx_N"));
  }
  if (c.config.bending.present)
    c.bendingTest->add(named("loader_displacement_m"), wallForce(c.loader, 2),
                       (long long)c.scene.bonds.size() - (long long)named("bonds_intact"));
}

} // namespace icedem
