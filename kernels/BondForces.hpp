#pragma once
/// \brief Parallel-bond forces, moments and the break test (kernel "icedem::bonds"): each bond
/// evaluated once, with its operands in id order, into both of its rows; the rows are summed per
/// particle by the contact kernel (gatherBondForces), so no atomics.
#include "State.hpp"
#include "models/ParallelBond.hpp"

namespace icedem {

/// \brief Reads the two operands of the bond between i and j in canonical (lower id first) order.
KOKKOS_FORCEINLINE_FUNCTION BondPair canonicalPair(const ParticleState &ps, int a, int b) {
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

/// \brief The slot of particle j's row that holds its bond with particle i (-1: none).
KOKKOS_FORCEINLINE_FUNCTION int mirrorSlot(const BondState &bs, int j, int i) {
  for (int s = 0; s < bs.capacity; ++s) {
    const int p = bs.partner(j, s);
    if (p < 0)
      return -1;
    if (p == i)
      return s;
  }
  return -1;
}

/// \brief The bond in slot s of particle i's row (partner j), evaluated from that row's state with
/// its operands in canonical order (iIsA: i has the lower id). Either row of a bond gives the same
/// bits: both hold the same state.
KOKKOS_FORCEINLINE_FUNCTION BondForce evaluateSlot(const ParticleState &ps, const BondState &bs, const BondLaw &law,
                                                   double dt, int i, int s, int j, bool iIsA) {
  const BondPair pair = canonicalPair(ps, iIsA ? i : j, iIsA ? j : i); // one copy of the loads
  BondIncrement old;
  old.shear = load3(bs.shear, i, s);
  old.bending = load3(bs.bending, i, s);
  old.twist = bs.twist(i, s);
  return evaluateBond(law, pair, bs.restLength(i, s), old, dt);
}

/// \brief Writes a bond's new incremental state into slot s of particle i's row.
KOKKOS_FORCEINLINE_FUNCTION void storeSlotState(const BondState &bs, int i, int s, const BondIncrement &state) {
  store3(bs.shear, i, s, state.shear);
  store3(bs.bending, i, s, state.bending);
  bs.twist(i, s) = StateReal(state.twist);
}

/// \brief One bond slot's part of the bond kernel: evaluates the bond in slot s of particle i's
/// row if this row is the one that evaluates it. Returns false at the row's first empty slot.
struct BondSlotKernel {
  ParticleState ps;
  BondState bs;
  BondLaw law;
  double dt;

  KOKKOS_FORCEINLINE_FUNCTION bool operator()(int i, int s) const {
    const int j = bs.partner(i, s);
    if (j < 0)
      return false;
    const bool ghost = j >= ps.nOwned, iIsA = ps.id(i) < ps.id(j);
    if (!iIsA && !ghost)
      return true; // j's own evaluation writes this row
    if (!bs.intact(i, s))
      return true;
    const int m = ghost ? -1 : mirrorSlot(bs, j, i);
    const BondForce r = evaluateSlot(ps, bs, law, dt, i, s, j, iIsA);
    if (r.broken) {
      bs.intact(i, s) = 0;
      if (m >= 0)
        bs.intact(j, m) = 0;
      return true;
    }
    storeSlotState(bs, i, s, r.state);
    if (iIsA) {
      store3(bs.force, i, s, r.forceOnA);
      store3(bs.torque, i, s, r.torqueOnA);
    } else { // a ghost of lower id
      store3(bs.force, i, s, -r.forceOnA);
      store3(bs.torque, i, s, r.torqueOnB);
    }
    if (m >= 0) {
      storeSlotState(bs, j, m, r.state);
      store3(bs.force, j, m, -r.forceOnA);
      store3(bs.torque, j, m, r.torqueOnB);
    }
    return true;
  }
};

/// \brief Particle i's intact bonds, each evaluated from i's own row, summed into f and t in slot
/// order (device code, KernelItems::Fused). A bond is then evaluated from both of its ends, each
/// end writing only its own row: the two evaluations take the same operands in the same order
/// from the same state, so they agree bit for bit on the new state and the break, and the sum is
/// the one gatherBondForces makes of the rows that one evaluation writes. Nothing is written to
/// the rows' force and torque.
KOKKOS_INLINE_FUNCTION void ownSideBondForces(const ParticleState &ps, const BondState &bs, const BondLaw &law,
                                              double dt, int i, Vec3 &f, Vec3 &t) {
  for (int s = 0; s < bs.capacity; ++s) {
    const int j = bs.partner(i, s);
    if (j < 0)
      break;
    if (!bs.intact(i, s))
      continue;
    const bool iIsA = ps.id(i) < ps.id(j);
    const BondForce r = evaluateSlot(ps, bs, law, dt, i, s, j, iIsA);
    if (r.broken) {
      bs.intact(i, s) = 0;
      continue;
    }
    storeSlotState(bs, i, s, r.state);
    f += iIsA ? r.forceOnA : -r.forceOnA;
    t += iIsA ? r.torqueOnA : r.torqueOnB;
  }
}

/// \brief Evaluates every intact bond once, from its lower-id particle (kernel "icedem::bonds"):
/// its new incremental state and its break decision go into both rows, and the force and torque
/// on each of the two particles into that particle's slot (`bs.force`, `bs.torque`), so that each
/// row holds exactly what an evaluation from its own side would give (the force on the higher-id
/// particle is the exact negation). A bond to a ghost (another rank's particle, which has no row
/// here) is evaluated from this rank's side, whichever id is lower, as that rank does from its
/// own. The rows' forces are summed per particle by gatherBondForces.
///
/// Each bond is written by exactly one slot, and no slot reads what another writes (the operands
/// are particle fields, the state is the bond's own), so the slots are independent and the
/// result does not depend on how they are spread over threads. `items` picks the spread:
/// KernelItems::Slot makes every bond slot a work item (the items of one slot index run over
/// consecutive particles, which is contiguous in a LayoutLeft row: a sheet of 1e4 particles gives
/// a GPU six times the threads), KernelItems::Particle makes an item of each particle, which walks
/// its row (the CPUs' choice: a particle's operands are read once).
inline void computeBondForces(const ParticleState &ps, const BondState &bs, const BondLaw &law, double dt,
                              KernelItems items) {
  const int cap = bs.capacity, n = ps.nOwned;
  const BondSlotKernel slot{ps, bs, law, dt};
  if (items == KernelItems::Slot) {
    Kokkos::parallel_for(
        "icedem::bonds",
        Kokkos::RangePolicy<ExecSpace, LightWeight, Kokkos::IndexType<long long>>(0, (long long)n * cap),
        KOKKOS_LAMBDA(const long long k) {
          const int i = int(k % n), s = int(k / n);
          if (slot.ps.flags(i) != kFrozen) // a finished batch case: its bonds stay as they ended
            slot(i, s);
        });
  } else {
    Kokkos::parallel_for(
        "icedem::bonds", RangePolicy(0, n), KOKKOS_LAMBDA(const int i) {
          if (slot.ps.flags(i) == kFrozen)
            return;
          for (int s = 0; s < cap && slot(i, s); ++s) {
          }
        });
  }
}

/// \brief The force and torque of particle i's intact bonds, summed over its slots in slot order
/// (device code, called by the contact kernel once computeBondForces has run).
KOKKOS_INLINE_FUNCTION void gatherBondForces(const BondState &bs, int i, Vec3 &f, Vec3 &t) {
  for (int s = 0; s < bs.capacity; ++s) {
    if (bs.partner(i, s) < 0)
      break;
    if (!bs.intact(i, s))
      continue;
    f += load3(bs.force, i, s);
    t += load3(bs.torque, i, s);
  }
}

/// \brief Intact bond rows of the particles with id in [idBegin, idEnd) (each bond counts twice;
/// kernel "icedem::count_bonds").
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
