#pragma once
/// \brief Geometry builders: bonded ice plates (hexagonal or cubic packing), free spheres, walls.
#include "../config/CaseConfig.hpp"
#include "../sim/Scene.hpp"

namespace icedem {

/// \brief Adds a bonded plate of particles of diameter D: centres from `origin` over
/// length x width, `layers` layers D apart; "hex" packs each layer as a triangular lattice
/// (rows D sqrt(3)/2 apart, every other row shifted D/2), "cubic" as a square one. Every pair of
/// particles whose centres are D apart (within 1e-6 D) is bonded. Returns the first index.
int addPlate(Scene &scene, const PlateConfig &plate, double diameter, double density);

/// \brief Bonds every pair of particles in [first, end) whose centre distance is within
/// `maxDistance` (a spatial hash; used by the lattice builders).
void bondNeighbours(Scene &scene, int first, double maxDistance);

/// \brief The scene of a case: plate, spheres and walls.
Scene buildScene(const CaseConfig &config);

/// \brief The laws and numerical settings of a case (time step included); throws ConfigError for
/// a given dt above the stable bound.
SimParams buildParams(const CaseConfig &config, const Scene &scene, TimeStepBound *bound = nullptr);

} // namespace icedem
