#pragma once
/// \brief Velocity-Verlet integration of translation and rotation with gravity (kernels
/// "icedem::integrate_drift", fused with the largest-displacement reduction, and
/// "icedem::integrate_kick"). Fixed particles stay put; driven ones move at the boundary velocity.
#include "State.hpp"

namespace icedem {

/// \brief Half kick with the current forces, then a full drift; returns the largest squared
/// displacement since the last contact-list build.
inline double integrateDrift(const ParticleState &ps, double dt, const Vec3 &gravity, const Vec3 &driveVelocity) {
  double maxDisp2 = 0.0;
  Kokkos::parallel_reduce(
      "icedem::integrate_drift", RangePolicy(0, ps.n),
      KOKKOS_LAMBDA(const int i, double &localMax) {
        const int flag = ps.flags(i);
        if (flag == kFixed)
          return;
        if (flag == kDriven) {
          store3(ps.v, i, driveVelocity);
          store3(ps.w, i, Vec3{});
        } else {
          const double invM = 1.0 / ps.mass(i), invI = 1.0 / ps.inertia(i);
          store3(ps.v, i, load3(ps.v, i) + (0.5 * dt) * (invM * load3(ps.f, i) + gravity));
          store3(ps.w, i, load3(ps.w, i) + (0.5 * dt * invI) * load3(ps.t, i));
        }
        const Vec3 x = load3(ps.x, i) + dt * load3(ps.v, i);
        store3(ps.x, i, x);
        const Vec3 d = x - load3(ps.xRef, i);
        const double d2 = dot(d, d);
        if (d2 > localMax)
          localMax = d2;
      },
      Kokkos::Max<double>(maxDisp2));
  return maxDisp2;
}

/// \brief Second half kick with the new forces.
inline void integrateKick(const ParticleState &ps, double dt, const Vec3 &gravity) {
  Kokkos::parallel_for(
      "icedem::integrate_kick", RangePolicy(0, ps.n), KOKKOS_LAMBDA(const int i) {
        if (ps.flags(i) != kFree)
          return;
        const double invM = 1.0 / ps.mass(i), invI = 1.0 / ps.inertia(i);
        store3(ps.v, i, load3(ps.v, i) + (0.5 * dt) * (invM * load3(ps.f, i) + gravity));
        store3(ps.w, i, load3(ps.w, i) + (0.5 * dt * invI) * load3(ps.t, i));
      });
}

} // namespace icedem
