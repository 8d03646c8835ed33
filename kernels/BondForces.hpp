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

/// \brief The incremental state in slot s of particle i's row.
KOKKOS_FORCEINLINE_FUNCTION BondIncrement loadSlotState(const BondState &bs, int i, int s) {
  return BondIncrement{load3(bs.shear, i, s), load3(bs.bending, i, s), double(bs.twist(i, s))};
}

/// \brief The bond in slot s of particle i's row (partner j), evaluated from the state in slot q
/// of particle r's row (by default i's own) with its operands in canonical order (iIsA: i has the
/// lower id). Either row of a bond gives the same bits where both hold the same state.
KOKKOS_FORCEINLINE_FUNCTION BondForce evaluateSlot(const ParticleState &ps, const BondState &bs, const BondLaw &law,
                                                   double dt, int i, int s, int j, bool iIsA, int r = -1, int q = -1) {
  const BondPair pair = canonicalPair(ps, iIsA ? i : j, iIsA ? j : i); // one copy of the loads
  if (r < 0) {
    r = i;
    q = s;
  }
  return evaluateBond(law, pair, bs.restLength(i, s), loadSlotState(bs, r, q), dt);
}

/// \brief Writes a bond's new incremental state into slot s of particle i's row.
KOKKOS_FORCEINLINE_FUNCTION void storeSlotState(const BondState &bs, int i, int s, const BondIncrement &state) {
  store3(bs.shear, i, s, state.shear);
  store3(bs.bending, i, s, state.bending);
  bs.twist(i, s) = StateReal(state.twist);
}

/// \brief A mirror slot that names none: the bond's partner is a ghost, or its rows were not
/// paired (BondState::mirror's empty value).
constexpr unsigned char kNoMirror = 255;

/// \brief One bond slot's part of the bond kernel: evaluates the bond in slot s of particle i's
/// row if this row is the one that evaluates it. Returns false at the row's first empty slot.
///
/// With `lowerRows`, the new state of a bond between two owned particles whose rows are paired (a
/// mirror slot) goes into its lower-id particle's row alone, and the force and torque on each end
/// into both rows as before: the lower-id rows then hold the bonds' current state
/// (BondRowsCurrent::Lower; settleBondRows copies it into the other rows before the state is
/// read), and the partner's row takes 48 bytes a bond instead of 104. A bond that breaks leaves
/// both rows the state it was evaluated from, as writing both rows does. (Leaving the partner's
/// force and torque in the lower-id row too, for the contact kernel to read there, made the
/// contact kernel's reads of the partner's row cost more than the writes saved.)
struct BondSlotKernel {
  ParticleState ps;
  BondState bs;
  BondLaw law;
  double dt;
  bool lowerRows = false;

  KOKKOS_FORCEINLINE_FUNCTION bool operator()(int i, int s) const {
    const int j = bs.partner(i, s);
    if (j < 0)
      return false;
    const bool ghost = j >= ps.nOwned, iIsA = ps.id(i) < ps.id(j);
    if (!iIsA && !ghost)
      return true; // j's own evaluation writes this row
    if (!bs.intact(i, s))
      return true;
    // lowerRows: a paired partner row is found through its mirror slot and takes no new state.
    const bool lower = lowerRows && !ghost && bs.mirror(i, s) != kNoMirror;
    const int m = ghost ? -1 : lower ? int(bs.mirror(i, s)) : mirrorSlot(bs, j, i);
    const BondForce r = evaluateSlot(ps, bs, law, dt, i, s, j, iIsA);
    if (r.broken) {
      bs.intact(i, s) = 0;
      if (m >= 0) {
        bs.intact(j, m) = 0;
        if (lower)
          storeSlotState(bs, j, m, loadSlotState(bs, i, s)); // the state it was evaluated from
      }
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
      if (!lower)
        storeSlotState(bs, j, m, r.state);
      store3(bs.force, j, m, -r.forceOnA);
      store3(bs.torque, j, m, r.torqueOnB);
    }
    return true;
  }
};

/// \brief How the fused kernel reads and writes the incremental state of a bond between two owned
/// particles, whose two rows hold it twice. Own: each end reads its own row and writes its new
/// state there (both rows hold the current state before and after). The two turns read one row,
/// which both ends read and neither writes, and write the other, which only its own particle
/// writes: LowerToHigher reads the row of the lower-id end and writes the higher-id end's,
/// HigherToLower the other way round. Taken in turn, each bond's state is read once and written
/// once a step instead of twice each, and the row a step reads holds the current state: after a
/// LowerToHigher step the higher-id rows do, after a HigherToLower step the lower-id rows
/// (BondRowsCurrent, settleBondRows). A bond to a ghost, or a row without mirror slots, is always
/// Own.
enum class BondTurn : int { Own = 0, LowerToHigher = 1, HigherToLower = 2 };

/// \brief Which rows of the bonds between owned particles hold the current incremental state.
enum class BondRowsCurrent : int { Both = 0, Lower = 1, Higher = 2 };

/// \brief Whether particle i (iIsA: the lower id of the pair) reads its bond's state from its
/// partner's row and writes its own row in the turn t; otherwise it reads its own row, and writes
/// it only where t is Own.
KOKKOS_FORCEINLINE_FUNCTION bool readsPartnerRow(BondTurn t, bool iIsA) {
  return t == BondTurn::LowerToHigher ? !iIsA : t == BondTurn::HigherToLower ? iIsA : false;
}

/// \brief One intact bond of particle i's row evaluated from that row, or from its partner's in a
/// turn (ownSideBondForces), nothing stored yet.
struct OwnSideBond {
  BondForce r;
  int s = 0;
  int j = 0;
  int m = -1; ///< the partner's slot the state was read from (-1: i's own)
  bool iIsA = false;
  bool writes = true; ///< the new state goes into i's row

  KOKKOS_FORCEINLINE_FUNCTION static OwnSideBond evaluate(const ParticleState &ps, const BondState &bs,
                                                          const BondLaw &law, double dt, int i, int s, BondTurn turn) {
    OwnSideBond b;
    b.s = s;
    b.j = bs.partner(i, s);
    b.iIsA = ps.id(i) < ps.id(b.j);
    const unsigned char mirror = turn == BondTurn::Own ? kNoMirror : bs.mirror(i, s);
    const BondTurn t = mirror == kNoMirror ? BondTurn::Own : turn;
    const bool fromPartner = readsPartnerRow(t, b.iIsA);
    b.m = fromPartner ? int(mirror) : -1;
    b.writes = t == BondTurn::Own || fromPartner;
    b.r = evaluateSlot(ps, bs, law, dt, i, s, b.j, b.iIsA, fromPartner ? b.j : i, fromPartner ? b.m : s);
    return b;
  }
  /// A broken bond is marked so in i's row (and a row written in a turn takes the state it was
  /// evaluated from: both rows of a broken bond keep its last state, as evaluating from both ends
  /// leaves them); an intact one stores its new state where i writes and adds its force and
  /// torque on i.
  KOKKOS_FORCEINLINE_FUNCTION void storeAndAdd(const BondState &bs, int i, Vec3 &f, Vec3 &t) const {
    if (r.broken) {
      bs.intact(i, s) = 0;
      if (m >= 0)
        storeSlotState(bs, i, s, loadSlotState(bs, j, m));
      return;
    }
    if (writes)
      storeSlotState(bs, i, s, r.state);
    f += iIsA ? r.forceOnA : -r.forceOnA;
    t += iIsA ? r.torqueOnA : r.torqueOnB;
  }
};

/// \brief Particle i's intact bonds, each evaluated from i's own side, summed into f and t in slot
/// order (device code, KernelItems::Fused). A bond is then evaluated from both of its ends, each
/// end writing only its own row: the two evaluations take the same operands in the same order
/// from the same state, so they agree bit for bit on the new state and the break, and the sum is
/// the one gatherBondForces makes of the rows that one evaluation writes. Nothing is written to
/// the rows' force and torque. Turns (a kernel of its own, BondTurn): both ends read the state
/// from the same row and one of them writes the other.
template <bool Turns = false>
KOKKOS_INLINE_FUNCTION void ownSideBondForces(const ParticleState &ps, const BondState &bs, const BondLaw &law,
                                              double dt, int i, Vec3 &f, Vec3 &t, BondTurn turn = BondTurn::Own) {
  for (int s = 0; s < bs.capacity; ++s) {
    const int j = bs.partner(i, s);
    if (j < 0)
      break;
    if (!bs.intact(i, s))
      continue;
    if constexpr (Turns) {
      OwnSideBond::evaluate(ps, bs, law, dt, i, s, turn).storeAndAdd(bs, i, f, t);
    } else { // each end on its own row: none of the turn's loads and tests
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
}

/// \brief Each bond slot's slot in its partner's row (kernel "icedem::bond_mirrors"), kNoMirror
/// where the partner is a ghost or its row does not hold the bond.
inline void computeBondMirrors(const ParticleState &ps, const BondState &bs) {
  const int cap = bs.capacity, nOwned = ps.nOwned;
  Kokkos::parallel_for(
      "icedem::bond_mirrors", RangePolicy(0, nOwned), KOKKOS_LAMBDA(const int i) {
        for (int s = 0; s < cap; ++s) {
          const int j = bs.partner(i, s);
          const int m = j >= 0 && j < nOwned ? mirrorSlot(bs, j, i) : -1;
          bs.mirror(i, s) = m >= 0 && m < int(kNoMirror) ? (unsigned char)m : kNoMirror;
        }
      });
}

/// \brief Copies the current incremental state of every intact bond between owned particles into
/// its other row (kernel "icedem::bond_rows"), so that both rows hold it again (`current`: the
/// rows that do now). Each particle writes only its own rows and reads only rows that hold the
/// current state, which nobody writes.
inline void settleBondRows(const ParticleState &ps, const BondState &bs, BondRowsCurrent current) {
  if (current == BondRowsCurrent::Both)
    return;
  const int cap = bs.capacity;
  const bool lowerCurrent = current == BondRowsCurrent::Lower;
  Kokkos::parallel_for(
      "icedem::bond_rows", RangePolicy(0, ps.nOwned), KOKKOS_LAMBDA(const int i) {
        for (int s = 0; s < cap; ++s) {
          const int j = bs.partner(i, s);
          if (j < 0)
            break;
          const unsigned char m = bs.mirror(i, s);
          if (m == kNoMirror || !bs.intact(i, s))
            continue;
          const bool iIsA = ps.id(i) < ps.id(j);
          if (iIsA == lowerCurrent)
            continue; // this row is a current one
          storeSlotState(bs, i, s, loadSlotState(bs, j, m));
        }
      });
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
                              KernelItems items, bool lowerRows = false) {
  const int cap = bs.capacity, n = ps.nOwned;
  const BondSlotKernel slot{ps, bs, law, dt, lowerRows};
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
