#pragma once
/// \brief The structure on its spring-damper and the wall that stands for it in the engine: after
/// each step, the structure takes the ice force on that wall and hands its new pose back
/// (towed: the carriage moves at constant velocity and the spring acts on the relative motion).
#include "../structure/StructureModel.hpp"
#include "Simulation.hpp"

namespace icedem {

/// Moves wall `wall` to where the structure is now (carriage offset plus structural displacement).
inline void placeStructure(Simulation &sim, int wall, const StructureModel &s, const Vec3 &towing) {
  const Eigen::Vector3d u = s.displacement(), du = s.velocity();
  sim.setWallMotion(wall, sim.time() * towing + Vec3{u[0], u[1], u[2]}, towing + Vec3{du[0], du[1], du[2]});
}

/// Advances the structure one step under the force on `wall`, then moves the wall.
inline void advanceStructure(Simulation &sim, int wall, StructureModel &s, const Vec3 &towing) {
  const double *f = sim.wallForces().data() + 3 * wall;
  s.step(Eigen::Vector3d(f[0], f[1], f[2]));
  placeStructure(sim, wall, s, towing);
}

} // namespace icedem
