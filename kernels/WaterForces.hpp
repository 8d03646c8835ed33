#pragma once
/// \brief Water forces (kernel "icedem::water"): buoyancy and drag on every free particle, added
/// to its own f and t.
#include "State.hpp"
#include "models/WaterLaw.hpp"

namespace icedem {

inline void computeWaterForces(const ParticleState &ps, const WaterLaw &law) {
  Kokkos::parallel_for(
      "icedem::water", RangePolicy(0, ps.n), KOKKOS_LAMBDA(const int i) {
        if (ps.flags(i) != kFree)
          return;
        const WaterForce wf = waterForce(law, load3(ps.x, i), load3(ps.v, i), load3(ps.w, i), ps.radius(i));
        add3(ps.f, i, wf.force);
        add3(ps.t, i, wf.torque);
      });
}

} // namespace icedem
