#pragma once
/// \brief Velocity-Verlet integration of translation and rotation with gravity: the first half
/// kick and the drift (kernel "icedem::integrate_drift"). Fixed particles stay put; driven ones
/// move at the boundary velocity.
#include "State.hpp"

namespace icedem {

/// \brief Half kick with the current forces, then a full drift. The second half kick is done by
/// the closing kernel (ClosingKernel.hpp), which also predicts the displacement of this drift,
/// or does this half kick and drift itself (ClosingSettings::drift), and the step skips this kernel.
inline void integrateDrift(const ParticleState &ps, double dt, const Vec3 &gravity, const Vec3 &driveVelocity) {
  Kokkos::parallel_for(
      "icedem::integrate_drift", RangePolicy(0, ps.nOwned), KOKKOS_LAMBDA(const int i) {
        const int flag = ps.flags(i);
        if (flag == kFixed || flag == kFrozen)
          return;
        // Every load first and the new velocity kept in registers: the loads go out together,
        // and the drift does not read back the velocity it has just stored.
        const Vec3 x = load3(ps.x, i);
        Vec3 v = driveVelocity, w;
        if (flag != kDriven) {
          const double invM = 1.0 / ps.mass(i), invI = 1.0 / ps.inertia(i);
          v = load3(ps.v, i) + (0.5 * dt) * (invM * load3(ps.f, i) + gravity);
          w = load3(ps.w, i) + (0.5 * dt * invI) * load3(ps.t, i);
        }
        store3(ps.v, i, v);
        store3(ps.w, i, w);
        store3(ps.x, i, x + dt * v);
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
