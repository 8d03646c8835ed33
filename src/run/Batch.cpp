// The cases of a run in one engine.
#include "Batch.hpp"
#include "../geometry/Builders.hpp"
#include "../physics/CaseLaws.hpp"

#include <algorithm>

namespace icedem {

namespace {
/// The y extent of a scene: its particles and its structures (surfaces of revolution).
std::pair<double, double> sceneExtentY(const Scene &scene) {
  double lo = 1e300, hi = -1e300;
  for (const auto &p : scene.particles) {
    lo = std::min(lo, p.x.y - p.radius);
    hi = std::max(hi, p.x.y + p.radius);
  }
  for (const auto &w : scene.walls) {
    double r = 0.0;
    for (int k = 0; k < w.profilePoints; ++k)
      r = std::max(r, w.profileR[k]);
    lo = std::min(lo, w.point.y - r);
    hi = std::max(hi, w.point.y + r);
  }
  return {lo, hi};
}
} // namespace

Placement appendSideBySide(Scene &merged, const Scene &scene, const std::string &name, bool sideBySide) {
  Placement at;
  at.firstParticle = int(merged.particles.size());
  at.firstWall = int(merged.walls.size());
  if (sideBySide) {
    for (size_t k = 0; k < scene.walls.size(); ++k)
      if (scene.walls[k].type != WallType::Revolution)
        throw ConfigError(name + ": wall '" + scene.wallNames[k] +
                          "' is a plane or cylinder; a batch holds only cases whose walls are structures");
    if (!merged.particles.empty()) {
      double dMax = 0.0;
      for (const auto &p : scene.particles)
        dMax = std::max(dMax, 2.0 * p.radius);
      for (const auto &p : merged.particles)
        dMax = std::max(dMax, 2.0 * p.radius);
      const double gap = std::max(1.0, 10.0 * dMax);
      at.shiftY = sceneExtentY(merged).second + gap - sceneExtentY(scene).first;
    }
  }
  for (auto p : scene.particles) {
    p.x.y += at.shiftY;
    merged.particles.push_back(p);
  }
  for (const auto &b : scene.bonds)
    merged.bonds.push_back({b.i + at.firstParticle, b.j + at.firstParticle});
  for (size_t k = 0; k < scene.walls.size(); ++k) {
    Wall w = scene.walls[k];
    w.point.y += at.shiftY;
    if (sideBySide) {
      w.idBegin = at.firstParticle;
      w.idEnd = at.firstParticle + int(scene.particles.size());
    }
    merged.addWall(w, scene.wallNames[k], scene.role(k));
  }
  merged.beamExtents = scene.beamExtents;
  return at;
}

fs::path assignFolders(CaseList &cases, const std::string &outDir) {
  if (cases.size() > 1) {
    for (auto &c : cases)
      c->relDir = fs::path(c->casePath).stem();
    return outDir.empty() ? fs::path("runs") : fs::path(outDir);
  }
  cases[0]->relDir = ".";
  return outDir.empty() ? fs::path("runs") / fs::path(cases[0]->casePath).stem() : fs::path(outDir);
}

void placeCases(CaseList &cases, Scene &merged, SimParams &params) {
  const bool batch = cases.size() > 1;
  for (size_t ci = 0; ci < cases.size(); ++ci) {
    CaseRun &c = *cases[ci];
    if (c.scene.particles.empty()) { // not built yet (a sweep builds its variants to group them)
      c.scene = buildScene(c.config);
      c.params = buildParams(c.config, c.scene, &c.bound);
    }
    if (ci == 0) {
      params = c.params;
    } else {
      if (physicsKey(c.params) != physicsKey(params))
        throw ConfigError(c.casePath +
                          ": a batch needs the same ice, contact, bond, water and run settings in every case (they "
                          "differ from " +
                          cases[0]->casePath + ")");
      params.dt = std::min(params.dt, c.params.dt);
      params.contactCapacity = std::max(params.contactCapacity, c.params.contactCapacity);
    }
    const Placement at = appendSideBySide(merged, c.scene, c.casePath, batch);
    c.firstParticle = at.firstParticle;
    c.nParticles = int(c.scene.particles.size());
    c.firstWall = at.firstWall;
    c.shiftY = at.shiftY;
    merged.beamExtents = c.scene.beamExtents;
  }
  if (int(merged.walls.size()) > kMaxWalls)
    throw ConfigError("the run has " + std::to_string(merged.walls.size()) + " walls; at most " +
                      std::to_string(kMaxWalls) + " (fewer cases in one batch)");
}

void attachStructure(CaseRun &c, double dt) {
  for (int k = 0; k < c.nWalls(); ++k) {
    if (c.scene.role(k) == WallRole::Structure)
      c.legWalls.push_back(c.firstWall + k);
    if (c.scene.role(k) == WallRole::Loader)
      c.loader = c.firstWall + k;
  }
  const StructureConfig &sc = c.config.structure;
  c.towing = sc.motion == "towed" ? Vec3{sc.velocity[0], sc.velocity[1], sc.velocity[2]} : Vec3{};
  const std::vector<double> dx = sc.legX.empty() ? std::vector<double>{0.0} : sc.legX;
  const std::vector<double> dy = sc.legY.empty() ? std::vector<double>{0.0} : sc.legY;
  c.structure = std::make_unique<StructureModel>(
      StructureModel::legs(dx, dy, sc.coupling, sc.mass, sc.dampingRatio, sc.stiffness, dt));
  c.legStepMaxForce.assign(c.legWalls.size(), std::vector<double>{0.0, 0.0});
  c.legSeriesFx.assign(c.jacket() ? c.legWalls.size() : 0, {});
  c.legSeriesFz.assign(c.jacket() ? c.legWalls.size() : 0, {});
}

} // namespace icedem
