#pragma once
/// \brief Wall-particle contacts (kernel "icedem::walls"): adds to each particle's f and t and
/// reduces the reaction force on every wall (one array reduction, no atomics).
#include "Reduce.hpp"
#include "State.hpp"
#include "models/ContactLaw.hpp"

namespace icedem {

/// \brief Most walls of a case.
constexpr int kMaxWalls = 8;

/// \brief Where every wall is now: its displacement from its reference point, and its velocity
/// (kinematic walls: velocity x time; a structure: its dynamic state). Passed by value.
struct WallMotion {
  Vec3 offset[kMaxWalls];
  Vec3 velocity[kMaxWalls];
};

/// \brief Functor of the wall kernel; the reduced value is 3 doubles per wall (force on it).
struct WallForceKernel {
  using value_type = double[];
  unsigned value_count;
  ParticleState ps;
  ContactState cs;
  WallView walls;
  ContactLaw law;
  WallMotion motion;
  double dt;
  int nWalls;

  KOKKOS_INLINE_FUNCTION void init(value_type v) const {
    for (unsigned k = 0; k < value_count; ++k)
      v[k] = 0.0;
  }
  KOKKOS_INLINE_FUNCTION void join(ICEDEM_JOIN_QUALIFIER value_type dst,
                                   const ICEDEM_JOIN_QUALIFIER value_type src) const {
    for (unsigned k = 0; k < value_count; ++k)
      dst[k] += src[k];
  }
  KOKKOS_INLINE_FUNCTION void operator()(const int i, value_type reaction) const {
    Vec3 f, t;
    const Vec3 x = load3(ps.x, i);
    const double r = ps.radius(i);
    for (int k = 0; k < nWalls; ++k) {
      const Wall w = walls(k);
      const WallContact c = wallContact(w, w.point + motion.offset[k], x, r);
      if (c.overlap <= 0.0) {
        store3(cs.wallHistory, i, k, Vec3{});
        continue;
      }
      // Operand a is the particle, b the wall (infinite mass, no spin).
      const Vec3 vRel = motion.velocity[k] - (load3(ps.v, i) + cross(load3(ps.w, i), c.lever * c.normal));
      const ContactForce cf = evaluateContact(law, law.normalStiffness(r, 0.0), ps.mass(i), c.normal, c.overlap, vRel,
                                              load3(cs.wallHistory, i, k), dt, c.lever, 0.0);
      store3(cs.wallHistory, i, k, cf.history);
      f += cf.forceOnA;
      t += cf.torqueOnA;
      reaction[3 * k + 0] -= cf.forceOnA.x;
      reaction[3 * k + 1] -= cf.forceOnA.y;
      reaction[3 * k + 2] -= cf.forceOnA.z;
    }
    add3(ps.f, i, f);
    add3(ps.t, i, t);
  }
};

/// \brief Runs the wall kernel; `reaction` receives 3 doubles per wall.
inline void computeWallForces(const ParticleState &ps, const ContactState &cs, const WallView &walls, int nWalls,
                              const ContactLaw &law, const WallMotion &motion, double dt, double *reaction) {
  if (nWalls == 0)
    return;
  WallForceKernel k{(unsigned)(3 * nWalls), ps, cs, walls, law, motion, dt, nWalls};
  Kokkos::parallel_reduce("icedem::walls", RangePolicy(0, ps.n), k, reaction);
}

} // namespace icedem
