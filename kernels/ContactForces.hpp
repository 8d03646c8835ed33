#pragma once
/// \brief Particle-particle contact forces over the candidate list, gathered per particle
/// (kernel "icedem::contacts"); pairs joined by an intact bond are skipped. Writes f and t: the
/// particle's bond forces (its rows, summed in slot order) plus its contact forces.
#include "BondForces.hpp"
#include "ClosingKernel.hpp"
#include "State.hpp"
#include "WallForces.hpp"
#include "models/ContactLaw.hpp"

#include <type_traits>

namespace icedem {

/// \brief True when i and j share an intact bond.
KOKKOS_INLINE_FUNCTION bool intactBondBetween(const BondState &bs, int i, int j) {
  for (int s = 0; s < bs.capacity; ++s) {
    const int p = bs.partner(i, s);
    if (p < 0)
      return false;
    if (p == j)
      return bs.intact(i, s) != 0;
  }
  return false;
}

/// \brief Particle i's bond row as the contact loop's test needs it, loaded once into registers:
/// the row's partners up to its end (-1 past it) and a bit per slot set while that bond holds.
/// Rows of up to kSlots slots (every lattice of the cases: 4, 6 or 8) are held whole; a longer row
/// is scanned in memory for each candidate (intactBondBetween). The answer is intactBondBetween's
/// for every row: the first slot whose partner is j decides.
struct BondRowTest {
  static constexpr int kSlots = 8;
  int partner[kSlots];
  unsigned intactSlots = 0u;
  bool held = false;

  KOKKOS_INLINE_FUNCTION BondRowTest(const BondState &bs, int i) : held(bs.capacity <= kSlots) {
    bool ended = !held;
#if defined(__CUDA_ARCH__)
#pragma unroll
#endif
    for (int s = 0; s < kSlots; ++s) {
      const int p = ended || s >= bs.capacity ? -1 : bs.partner(i, s);
      ended = ended || p < 0;
      partner[s] = p;
      if (p >= 0 && bs.intact(i, s) != 0)
        intactSlots |= 1u << s;
    }
  }

  /// True when i and j share an intact bond (j >= 0).
  KOKKOS_INLINE_FUNCTION bool intactBondTo(const BondState &bs, int i, int j) const {
    if (!held)
      return intactBondBetween(bs, i, j);
#if defined(__CUDA_ARCH__)
#pragma unroll
#endif
    for (int s = 0; s < kSlots; ++s)
      if (partner[s] == j)
        return ((intactSlots >> s) & 1u) != 0u;
    return false;
  }
};

/// \brief Contact of spheres a and b (canonical order) with tangential history h.
template <class Law>
KOKKOS_INLINE_FUNCTION ContactForce pairContact(const ParticleState &ps, const ContactLaw &law, int a, int b,
                                                const Vec3 &h, double dt, bool &touching) {
  const Vec3 xa = load3(ps.x, a), xb = load3(ps.x, b);
  const double ra = ps.radius(a), rb = ps.radius(b);
  const Vec3 d = xb - xa;
  const double dist = norm(d);
  const double overlap = ra + rb - dist;
  touching = overlap > 0.0 && dist > 0.0;
  if (!touching)
    return ContactForce{};
  const Vec3 n = (1.0 / dist) * d;
  const double la = ra - 0.5 * overlap, lb = rb - 0.5 * overlap;
  const Vec3 vRel =
      (load3(ps.v, b) + cross(load3(ps.w, b), -lb * n)) - (load3(ps.v, a) + cross(load3(ps.w, a), la * n));
  const double ma = ps.mass(a), mb = ps.mass(b);
  const double spin = 0.5 * dot(load3(ps.w, a) + load3(ps.w, b), n);
  return evaluateContact<Law>(law, ra, rb, ma * mb / (ma + mb), n, overlap, vRel, h, dt, la, lb, spin);
}

/// \brief A slot's contact evaluated, nothing stored yet (SlotContact::evaluate, then
/// storeHistory, or SlotOutcome).
struct SlotContact {
  ContactForce r;
  Vec3 h; ///< the slot's history before
  bool iIsA = false, touching = false;

  template <class Law>
  KOKKOS_INLINE_FUNCTION static SlotContact evaluate(const ParticleState &ps, const ContactState &cs,
                                                     const ContactLaw &law, double dt, int i, int s, int j) {
    SlotContact c;
    c.iIsA = ps.id(i) < ps.id(j);
    c.h = load3(cs.history, i, s);
    // The operands put in canonical order first, so that the law is evaluated by one copy of its
    // code whichever end the particle is (two calls would inline it twice, and a warp whose lanes
    // hold both kinds of end would run the two copies one after the other).
    const int a = c.iIsA ? i : j, b = c.iIsA ? j : i;
    c.r = pairContact<Law>(ps, law, a, b, c.h, dt, c.touching);
    return c;
  }
  /// Whether the slot's new history is stored. A pair apart gets a zero history (Vec3{}); where the
  /// slot holds those bits already, as it does from the step after the pair parted, the store is
  /// left out: the slot keeps the same bits.
  KOKKOS_INLINE_FUNCTION bool storesHistory() const { return touching || !positiveZero(h); }
  /// Stores the slot's new history where storesHistory.
  KOKKOS_INLINE_FUNCTION void storeHistory(const ContactState &cs, int i, int s) const {
    if (storesHistory())
      store3(cs.history, i, s, r.history);
  }
  /// The force and torque on i of a touching pair.
  KOKKOS_INLINE_FUNCTION Vec3 forceOnI() const {
    return iIsA ? r.forceOnA : -r.forceOnA; // the exact negation: adding it is subtracting forceOnA
  }
  KOKKOS_INLINE_FUNCTION Vec3 torqueOnI() const { return iIsA ? r.torqueOnA : r.torqueOnB; }
};

/// \brief What an evaluated slot leaves for particle i: its force and torque on i, its new history
/// and whether that is stored, taken from a SlotContact at once. The marked slots' loop holds one
/// of these while it evaluates the next slot: 9 values instead of the SlotContact's 15 (the fused
/// kernel takes 136-140 registers a thread so, 152 holding the SlotContact; ptxas, sm_90). The same
/// values and stores as SlotContact::storeHistory followed by adding its force and torque.
struct SlotOutcome {
  Vec3 f, t, history;
  bool touching = false, store = false;
  KOKKOS_INLINE_FUNCTION explicit SlotOutcome(const SlotContact &c)
      : f(c.touching ? c.forceOnI() : Vec3{}), t(c.touching ? c.torqueOnI() : Vec3{}), history(c.r.history),
        touching(c.touching), store(c.storesHistory()) {}
  KOKKOS_INLINE_FUNCTION void storeAndAdd(const ContactState &cs, int i, int s, Vec3 &fi, Vec3 &ti) const {
    if (store)
      store3(cs.history, i, s, history);
    if (touching) {
      fi += f;
      ti += t;
    }
  }
};

/// \brief The contact of particle i with the candidate j in its slot s, a pair without an intact
/// bond (device code): writes the slot's new tangential history and, when the pair touches, the
/// force and torque on i (true). A bonded pair has no contact history: its slot's history is zero
/// from the pair's first candidate row on (a new pair starts at zero, a rebuild carries the zero
/// by partner id) and is written only once the bond has broken, and bonds never form again; so
/// the caller passes over a bonded pair's slot and nothing is stored.
template <class Law>
KOKKOS_INLINE_FUNCTION bool slotContact(const ParticleState &ps, const ContactState &cs, const ContactLaw &law,
                                        double dt, int i, int s, int j, Vec3 &f, Vec3 &t) {
  const SlotContact c = SlotContact::evaluate<Law>(ps, cs, law, dt, i, s, j);
  c.storeHistory(cs, i, s);
  if (!c.touching)
    return false;
  f = c.forceOnI();
  t = c.torqueOnI();
  return true;
}

/// \brief The lowest set bit of m != 0.
KOKKOS_INLINE_FUNCTION int lowestSetBit(unsigned m) {
#if defined(__CUDA_ARCH__)
  return __ffs(int(m)) - 1;
#else
  return __builtin_ctz(m);
#endif
}

/// \brief The candidate slots that a screening pass looks at first: a particle's first 32.
constexpr int kScreenedSlots = 32;

/// \brief The screening pass over particle i's first `screened` candidate slots (device code):
/// it stores nothing, so that its loads need not wait on stores, and marks the slots with work, a
/// pair without an intact bond that is within a margin of touching or whose history is not yet
/// +0.0. The margin (a gap of 1e-6 of the radii's sum) is far beyond round-off, so every slot that
/// touches or stores is marked: evaluating the marked slots in slot order gives the bits of
/// evaluating every slot.
KOKKOS_INLINE_FUNCTION unsigned slotsWithWork(const ParticleState &ps, const BondState &bs, const ContactState &cs,
                                              const BondRowTest &bonds, int i, int screened) {
  unsigned work = 0u;
  const Vec3 xi = load3(ps.x, i);
  const double ri = ps.radius(i);
  for (int s = 0; s < screened; ++s) {
    const int j = cs.partner(i, s);
    if (bonds.intactBondTo(bs, i, j))
      continue;
    const Vec3 d = load3(ps.x, j) - xi;
    const double reach = (1.0 + 1e-6) * (ri + ps.radius(j));
    if (dot(d, d) < reach * reach || !positiveZero(load3(cs.history, i, s)))
      work |= 1u << s;
  }
  return work;
}

/// \brief Whether the contact loop screens a particle's candidates first (ParticleForces): on a
/// GPU backend, where it measured 0.95-0.98x the step from 1e6 particles up; not on a host
/// backend, where it gave the bond row test's gain back (docs/performance.md).
constexpr bool kScreenCandidates = !Kokkos::SpaceAccessibility<Kokkos::HostSpace, MemSpace>::accessible;

/// \brief The guard of a bond and contact kernel launched before the host has read the closing
/// sums of the step before (SimParams::forcesAhead): where those sums say that the particles will
/// have moved more than half the skin since the contact list was built, the kernel does nothing,
/// and the host rebuilds the list and launches it again. The test is the host's own, on the same
/// bits. Without `displacement2` the kernel always runs.
struct RebuildGuard {
  /// the closing sums' largest squared displacement (its bits), as the closing kernel before left
  /// it in device memory (ClosingSettings::displacementCopy, or TeamSums::largest)
  const long long *displacement2 = nullptr;
  double limit = 0.0; ///< the square of half the skin
  /// Where set, the first item zeroes it: the word into which this step's closing kernel gathers
  /// its largest displacement as a maximum (TeamSums::largest).
  long long *zero = nullptr;
  /// Where set, the first item zeroes it too: the word into which the next step's kernel, launched
  /// ahead and folded, gathers its flag (FoldedMotion::flag).
  long long *zeroNextFlag = nullptr;
  KOKKOS_INLINE_FUNCTION bool due() const { return displacement2 != nullptr && bitsDouble(*displacement2) > limit; }
};

/// \brief One particle's force and torque (device code): its bonds summed in slot order, either
/// from its rows' forces (the bond kernel has run) or, Fused, evaluated from its own end
/// (ownSideBondForces), then its touching candidates in slot order; written to f and t. Fused, the
/// items past the owned particles are the wall list's entries (ListedWallForces). Screened, a
/// first pass over the first 32 candidate slots stores nothing and marks the slots with work, and
/// the second evaluates those; the same bits as evaluating every slot.
template <class Law, bool Fused, bool Screened = kScreenCandidates, bool Turns = false, bool Folds = false>
struct ParticleForces {
  ParticleState ps;
  BondState bs;
  ContactState cs;
  BondLaw bondLaw;
  ContactLaw law;
  double dt;
  ListedWallForces<Law> walls;   ///< Fused: the wall list's entries, items nOwned on
  RebuildGuard guard;            ///< Fused: nothing is done where a rebuild is due
  BondTurn turn = BondTurn::Own; ///< Fused with Turns: how the bond rows' state is read and written
  /// Fused with Folds: each particle without a wall-list entry is also closed here (water, kick
  /// and drift with the settings `walls.s`), into the folded buffers (FoldedMotion).
  FoldedMotion fold;

  KOKKOS_INLINE_FUNCTION void operator()(const int i) const {
    if constexpr (Fused) {
      if (i == 0 && guard.zero != nullptr)
        *guard.zero = 0;
      if (i == 0 && guard.zeroNextFlag != nullptr)
        *guard.zeroNextFlag = 0;
      if (guard.due())
        return;
    }
    if constexpr (Fused) {
      if (i >= ps.nOwned) {
        walls(i - ps.nOwned);
        return;
      }
    }
    Vec3 fb, tb, f, t;
    if (ps.flags(i) == kFrozen) { // a finished batch case: no forces, its bonds stay as they ended
      store3(ps.f, i, f);
      store3(ps.t, i, t);
      if constexpr (Fused && Folds)
        if (fold.closesInForces(i))
          fold.still(ps, i);
      return;
    }
    if constexpr (Fused)
      ownSideBondForces<Turns>(ps, bs, bondLaw, dt, i, fb, tb, turn);
    else
      gatherBondForces(bs, i, fb, tb);
    const int count = cs.count(i) < cs.capacity ? cs.count(i) : cs.capacity;
    const BondRowTest bonds(bs, i); // after the bonds: one that broke this step counts as broken
    // Screened, the first pass over the first 32 slots marks the slots with work (slotsWithWork),
    // and the second evaluates the marked slots in slot order.
    const int screened = Screened ? (count < kScreenedSlots ? count : kScreenedSlots) : 0;
    const unsigned work = Screened ? slotsWithWork(ps, bs, cs, bonds, i, screened) : 0u;
    if constexpr (Screened) {
      // The marked slots two at a time: both evaluated before either stores (they read no
      // history but their own), so that their chains of loads and arithmetic overlap, then stored
      // and added in slot order: the sums of one at a time.
      unsigned left = work;
      while (left != 0u) {
        const int s1 = lowestSetBit(left);
        left &= left - 1u;
        const SlotOutcome c1(SlotContact::evaluate<Law>(ps, cs, law, dt, i, s1, cs.partner(i, s1)));
        if (left == 0u) {
          c1.storeAndAdd(cs, i, s1, f, t);
          break;
        }
        const int s2 = lowestSetBit(left);
        left &= left - 1u;
        const SlotOutcome c2(SlotContact::evaluate<Law>(ps, cs, law, dt, i, s2, cs.partner(i, s2)));
        c1.storeAndAdd(cs, i, s1, f, t);
        c2.storeAndAdd(cs, i, s2, f, t);
      }
    }
    for (int s = screened; s < count; ++s) {
      const int j = cs.partner(i, s);
      // Screened, the row held in registers is not kept past the screening pass for the few slots
      // beyond it (the same answer from the row in memory): 8 registers fewer in the contact kernel.
      if (Screened ? intactBondBetween(bs, i, j) : bonds.intactBondTo(bs, i, j))
        continue;
      Vec3 fc, tc;
      if (slotContact<Law>(ps, cs, law, dt, i, s, j, fc, tc)) {
        f += fc;
        t += tc;
      }
    }
    store3(ps.f, i, fb + f);
    store3(ps.t, i, tb + t);
    if constexpr (Fused && Folds)
      if (fold.closesInForces(i))
        closeParticle(ps, walls.s, i, FoldedSink{fold.flag, fold.limitBits}, NoWallContacts{}, fold);
  }
};

/// \brief Contact forces of every owned particle (kernel "icedem::contacts"), one item per
/// particle: its bond rows summed in slot order, then its touching candidates in slot order, into
/// f and t. (Spreading a particle's candidates over a vector of 8 lanes, their forces added in
/// slot order by the first lane, gives the same bits but ran slower on an H200 at every size from
/// 1e4 to 4e6 particles: 1.6x at 1e4, 5.4x at 4e6.)
template <class Law>
void computeContactForces(Law, const ParticleState &ps, const BondState &bs, const ContactState &cs,
                          const ContactLaw &law, double dt) {
  Kokkos::parallel_for("icedem::contacts", RangePolicy(0, ps.nOwned),
                       ParticleForces<Law, false>{ps, bs, cs, BondLaw{}, law, dt, ListedWallForces<Law>{},
                                                  RebuildGuard{}, BondTurn::Own, FoldedMotion{}});
}

/// \brief Bond and contact forces of every owned particle in one kernel (KernelItems::Fused,
/// "icedem::bonds_contacts"), one item per particle: its intact bonds evaluated from its own row
/// (ownSideBondForces: each bond from both ends, each end writing only its own row, so no bond
/// forces go through memory), then its touching candidates in slot order. The same bits as
/// computeBondForces followed by computeContactForces: the same sums in the same order. With
/// `walls` (the closing form ClosingItems::WallList), `walls.list.count` more items evaluate the
/// wall list's entries, beside the particles and independent of them (they read positions,
/// velocities and wall histories, which the bond and contact items do not write). With an active
/// `guard` (launched ahead of the host's rebuild decision), no item does anything where a rebuild
/// is due. `turn`: how the bond rows' state is read and written (BondTurn).
template <class Law>
void computeBondAndContactForces(Law, const ParticleState &ps, const BondState &bs, const ContactState &cs,
                                 const BondLaw &bondLaw, const ContactLaw &law, double dt,
                                 const ListedWallForces<Law> &walls = {}, const RebuildGuard &guard = {},
                                 BondTurn turn = BondTurn::Own, const FoldedMotion &fold = {}) {
  const int entries = walls.s.nWalls > 0 ? walls.list.count : 0;
  const RangePolicy items(0, ps.nOwned + entries);
  // A kernel without the turn's code, or without the fold's, where it does not take them: the
  // turn's would lengthen a small sheet's chains, the fold's take registers from its warps.
  const auto launch = [&](auto turns, auto folds) {
    Kokkos::parallel_for("icedem::bonds_contacts", items,
                         ParticleForces<Law, true, kScreenCandidates, decltype(turns)::value, decltype(folds)::value>{
                             ps, bs, cs, bondLaw, law, dt, walls, guard, turn, fold});
  };
  using Yes = std::true_type;
  using No = std::false_type;
  if (turn == BondTurn::Own)
    fold.active() ? launch(No{}, Yes{}) : launch(No{}, No{});
  else
    fold.active() ? launch(Yes{}, Yes{}) : launch(Yes{}, No{});
}

} // namespace icedem
