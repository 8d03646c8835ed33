#pragma once
/// \brief The structure on its springs and dampers and the walls that stand for its legs in the
/// engine: after each step, the structure takes the ice force on each leg's wall and hands each
/// leg's new pose back (towed: the carriage moves at constant velocity and the springs act on the
/// relative motion).
#include "../structure/StructureModel.hpp"
#include "Simulation.hpp"

#include <vector>

namespace icedem {

/// Moves each leg's wall to where the structure has it now (carriage offset plus structural
/// displacement); legs[k] is the wall of leg k.
inline void placeStructure(Simulation &sim, const std::vector<int> &legs, const StructureModel &s, const Vec3 &towing) {
  const Eigen::VectorXd u = s.displacement(), du = s.velocity();
  for (size_t k = 0; k < legs.size(); ++k)
    sim.setWallMotion(legs[k], sim.time() * towing + Vec3{u[3 * k], u[3 * k + 1], u[3 * k + 2]},
                      towing + Vec3{du[3 * k], du[3 * k + 1], du[3 * k + 2]});
}

/// Advances the structure one step under the force on its legs' walls, then moves the walls.
inline void advanceStructure(Simulation &sim, const std::vector<int> &legs, StructureModel &s, const Vec3 &towing) {
  Eigen::VectorXd f(3 * legs.size());
  for (size_t k = 0; k < legs.size(); ++k)
    for (int q = 0; q < 3; ++q)
      f[3 * k + q] = sim.wallForces()[3 * legs[k] + q];
  s.step(f);
  placeStructure(sim, legs, s, towing);
}

} // namespace icedem
