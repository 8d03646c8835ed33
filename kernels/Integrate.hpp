#pragma once
/// \brief Velocity-Verlet integration of translation and rotation with gravity: the first half
/// kick and the drift (kernel "icedem::integrate_drift"). Fixed particles stay put; driven ones
/// move at the boundary velocity.
#include "State.hpp"

namespace icedem {

/// \brief The arithmetic of every half kick and drift, in whichever kernel it runs (this drift
/// kernel, the closing kernel, the bond and contact kernel launched ahead): v + (dt/2)(f/m + g),
/// w + (dt/2 / I) t and x + dt v, each product and sum rounded on its own (mulRn, addRn), so that
/// the kernels give the same bits on a GPU too.
KOKKOS_FORCEINLINE_FUNCTION Vec3 kickVelocity(const Vec3 &v, double halfDt, double invM, const Vec3 &f,
                                              const Vec3 &gravity) {
  return addRn(v, mulRn(halfDt, addRn(mulRn(invM, f), gravity)));
}
KOKKOS_FORCEINLINE_FUNCTION Vec3 kickSpin(const Vec3 &w, double halfDtInvI, const Vec3 &t) {
  return addRn(w, mulRn(halfDtInvI, t));
}
KOKKOS_FORCEINLINE_FUNCTION Vec3 driftPosition(const Vec3 &x, double dt, const Vec3 &v) {
  return addRn(x, mulRn(dt, v));
}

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
          const double halfDt = mulRn(0.5, dt);
          v = kickVelocity(load3(ps.v, i), halfDt, invM, load3(ps.f, i), gravity);
          w = kickSpin(load3(ps.w, i), mulRn(halfDt, invI), load3(ps.t, i));
        }
        store3(ps.v, i, v);
        store3(ps.w, i, w);
        store3(ps.x, i, driftPosition(x, dt, v));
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
