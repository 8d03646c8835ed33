#pragma once
/// \brief The cases of a run placed in one engine: their scenes side by side, the laws they share,
/// their folders, and the structure each one drives.
#include "../sim/Simulation.hpp"
#include "CaseRun.hpp"

#include <memory>
#include <vector>

namespace icedem {

using CaseList = std::vector<std::unique_ptr<CaseRun>>;

/// \brief Where appendSideBySide put a scene: its first particle and wall in the merged scene,
/// and its shift along y.
struct Placement {
  int firstParticle = 0, firstWall = 0;
  double shiftY = 0.0;
};

/// \brief Appends `scene` to `merged`. Alone (`sideBySide` false) it goes in as it is; in a batch
/// it is shifted along y to lie clear of what `merged` holds (a gap of 10 particle diameters, at
/// least 1 m) and its walls touch only its own particles. A batch admits only walls that are
/// surfaces of revolution (structures): a plane or cylinder would reach the other scenes
/// (ConfigError naming `name`).
Placement appendSideBySide(Scene &merged, const Scene &scene, const std::string &name, bool sideBySide);

/// The run folder and each case's folder in it: a single case's own folder (runs/<case name>
/// unless outDir is given), or DIR/<case name> for each case of a batch.
fs::path assignFolders(CaseList &cases, const std::string &outDir);

/// Builds every case's scene and laws (unless built already) and places the scenes side by side along y (alone, a scene
/// goes in as it is) into `merged`, with the laws of the run in `params`: the smallest time step
/// and the largest contact capacity of the cases. A batch needs the same laws in every case and
/// at most kMaxWalls walls in all (ConfigError otherwise).
void placeCases(CaseList &cases, Scene &merged, SimParams &params);

/// Finds the case's structure and loader by their wall roles and sets up the structure's
/// spring-damper model (towed at the case's velocity, or on fixed ground).
void attachStructure(CaseRun &c, double dt);

} // namespace icedem
