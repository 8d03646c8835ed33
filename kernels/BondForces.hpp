#pragma once
/// \brief Parallel-bond forces, moments and the break test, gathered per particle (kernel
/// "icedem::bonds"). Each bond is evaluated from both of its rows with operands in id order, so
/// both rows get exactly opposite forces and the same break decision. Writes f and t.
#include "State.hpp"
#include "models/ParallelBond.hpp"

namespace icedem {

/// \brief Reads the two operands of the bond between i and j in canonical (lower id first) order.
KOKKOS_INLINE_FUNCTION BondPair canonicalPair(const ParticleState &ps, int a, int b) {
  BondPair p;
  p.xa = load3(ps.x, a);
  p.xb = load3(ps.x, b);
  p.va = load3(ps.v, a);
  p.vb = load3(ps.v, b);
  p.wa = load3(ps.w, a);
  p.wb = load3(ps.w, b);
  p.ra = ps.radius(a);
  p.rb = ps.radius(b);
  p.ma = ps.mass(a);
  p.mb = ps.mass(b);
  p.Ia = ps.inertia(a);
  p.Ib = ps.inertia(b);
  return p;
}

inline void computeBondForces(const ParticleState &ps, const BondState &bs, const BondLaw &law, double dt) {
  const int cap = bs.capacity;
  Kokkos::parallel_for(
      "icedem::bonds", RangePolicy(0, ps.nOwned), KOKKOS_LAMBDA(const int i) {
        Vec3 f, t;
        if (ps.flags(i) == kFrozen) { // a finished batch case: its bonds stay as they ended
          store3(ps.f, i, f);
          store3(ps.t, i, t);
          return;
        }
        const int idI = ps.id(i);
        for (int s = 0; s < cap; ++s) {
          const int j = bs.partner(i, s);
          if (j < 0)
            break;
          if (!bs.intact(i, s))
            continue;
          const bool iIsA = idI < ps.id(j);
          const BondPair pair = iIsA ? canonicalPair(ps, i, j) : canonicalPair(ps, j, i);
          BondIncrement old;
          old.shear = load3(bs.shear, i, s);
          old.bending = load3(bs.bending, i, s);
          old.twist = bs.twist(i, s);
          const BondForce r = evaluateBond(law, pair, bs.restLength(i, s), old, dt);
          if (r.broken) {
            bs.intact(i, s) = 0;
            continue;
          }
          store3(bs.shear, i, s, r.state.shear);
          store3(bs.bending, i, s, r.state.bending);
          bs.twist(i, s) = r.state.twist;
          if (iIsA) {
            f += r.forceOnA;
            t += r.torqueOnA;
          } else {
            f -= r.forceOnA;
            t += r.torqueOnB;
          }
        }
        store3(ps.f, i, f);
        store3(ps.t, i, t);
      });
}

/// \brief Number of intact bond rows (each bond counts twice) (kernel "icedem::count_bonds").
/// \brief Intact bond rows of the particles with id in [idBegin, idEnd) (each bond counts twice).
inline long long countIntactBondRows(const ParticleState &ps, const BondState &bs, int idBegin = 0,
                                     int idEnd = kAllIds) {
  const int cap = bs.capacity;
  long long total = 0;
  Kokkos::parallel_reduce(
      "icedem::count_bonds", RangePolicy(0, ps.nOwned),
      KOKKOS_LAMBDA(const int i, long long &sum) {
        if (ps.id(i) < idBegin || ps.id(i) >= idEnd)
          return;
        for (int s = 0; s < cap; ++s) {
          if (bs.partner(i, s) < 0)
            break;
          sum += bs.intact(i, s) ? 1 : 0;
        }
      },
      total);
  return total;
}

} // namespace icedem
