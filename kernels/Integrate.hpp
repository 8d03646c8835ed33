#pragma once
/// \brief Velocity-Verlet integration of translation and rotation with gravity: the first half
/// kick and the drift (kernel "icedem::integrate_drift"). Fixed particles stay put; driven ones
/// move at the boundary velocity.
#include "State.hpp"

namespace icedem {

/// \brief Half kick with the current forces, then a full drift. The second half kick is done by
/// the closing kernel (ClosingKernel.hpp), which also predicts the displacement of this drift.
inline void integrateDrift(const ParticleState &ps, double dt, const Vec3 &gravity, const Vec3 &driveVelocity) {
  Kokkos::parallel_for(
      "icedem::integrate_drift", RangePolicy(0, ps.nOwned), KOKKOS_LAMBDA(const int i) {
        const int flag = ps.flags(i);
        if (flag == kFixed || flag == kFrozen)
          return;
        if (flag == kDriven) {
          store3(ps.v, i, driveVelocity);
          store3(ps.w, i, Vec3{});
        } else {
          const double invM = 1.0 / ps.mass(i), invI = 1.0 / ps.inertia(i);
          store3(ps.v, i, load3(ps.v, i) + (0.5 * dt) * (invM * load3(ps.f, i) + gravity));
          store3(ps.w, i, load3(ps.w, i) + (0.5 * dt * invI) * load3(ps.t, i));
        }
        store3(ps.x, i, load3(ps.x, i) + dt * load3(ps.v, i));
      });
}

/// \brief Freezes the particles with id in [idBegin, idEnd) (kernel "icedem::freeze"): a batch
/// case that has finished costs the kernels no more work and stays as it ended.
inline void freezeParticles(const ParticleState &ps, int idBegin, int idEnd) {
  Kokkos::parallel_for(
      "icedem::freeze", RangePolicy(0, ps.n), KOKKOS_LAMBDA(const int i) {
        const int id = ps.id(i);
        if (id >= idBegin && id < idEnd)
          ps.flags(i) = kFrozen;
      });
}

} // namespace icedem
