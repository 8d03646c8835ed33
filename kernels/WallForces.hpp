#pragma once
/// \brief The walls' contact forces on the particles within reach of a wall (ClosingItems::WallList):
/// the list of those particles, built with the contact list, and the per-entry force, torque and
/// fixed-point reaction on each wall, evaluated as extra work items of the fused bond and contact
/// kernel (or as their own kernel "icedem::walls" beside the separate bond and contact kernels)
/// and added up by the closing kernel. Also what the closing kernel is given: the walls' motion
/// and its settings.
#include "State.hpp"
#include "models/ContactLaw.hpp"
#include "models/WaterLaw.hpp"

#include <algorithm>

namespace icedem {

/// \brief Most walls of one engine, the cases of a batch together (four jackets of four legs).
constexpr int kMaxWalls = 16;
/// \brief Newtons per unit of the fixed-point wall-force sums.
constexpr double kForceQuantum = 1.0 / 16777216.0;

/// \brief Where every wall is now: its displacement from its reference point, and its velocity
/// (kinematic walls: velocity x time; a structure: its dynamic state). Passed by value.
struct WallMotion {
  Vec3 offset[kMaxWalls];
  Vec3 velocity[kMaxWalls];
};

/// \brief What the closing kernel adds to the forces and how it integrates.
struct ClosingSettings {
  ContactLaw wallLaw;
  WallMotion motion;
  bool water = false;
  WaterLaw waterLaw;
  Vec3 gravity, driveVelocity;
  double dt = 0.0;
  int nWalls = 0;
  bool kick = true; ///< false: forces only (the first force evaluation), velocities unchanged
  /// With the kick, also the next step's first half kick and drift (integrateDrift's arithmetic):
  /// the state is left at the next step's positions and half-step velocities, and that step skips
  /// its drift kernel.
  bool drift = false;
  /// Where set (device memory), the closing reduction's last block also writes the largest squared
  /// displacement's bits there: the copy a kernel launched ahead tests (RebuildGuard), read from
  /// the device's own memory rather than across the bus from the host-readable sums.
  long long *displacementCopy = nullptr;
  /// false: the particles' total force and torque are not written back to f and t, which keep the
  /// bond and contact forces (a step after which nothing reads the state, whose next step's bond
  /// and contact kernel writes them again first); the kick and drift use the totals all the same.
  bool storeForces = true;
};

/// \brief Newtons in fixed point (units of kForceQuantum), for the wall-force sums.
KOKKOS_INLINE_FUNCTION long long quantizeForce(double f) { return llround(f / kForceQuantum); }

/// \brief The force of wall k on particle i in contact c (a particle a, the wall b of infinite
/// mass and no spin); updates the particle's tangential history against the wall.
template <class Law>
KOKKOS_INLINE_FUNCTION ContactForce wallForce(const ClosingSettings &s, const ParticleState &ps, const ContactState &cs,
                                              int i, int k, const WallContact &c, const Vec3 &v, const Vec3 &w) {
  const Vec3 vRel = s.motion.velocity[k] - (v + cross(w, c.lever * c.normal));
  const ContactForce cf = evaluateContact<Law>(s.wallLaw, ps.radius(i), 0.0, ps.mass(i), c.normal, c.overlap, vRel,
                                               load3(cs.wallHistory, i, k), s.dt, c.lever, 0.0);
  store3(cs.wallHistory, i, k, cf.history);
  return cf;
}

/// \brief The particles within reach of a wall (ClosingItems::WallList), for the wall forces to
/// be evaluated on them alone: built at every contact-list rebuild and whenever a wall has moved
/// by more than half the Verlet skin since the list was built (buildWallList), with a reach of
/// 1.5 skins. Between two rebuilds of the contact list a particle stays within half a skin of its
/// reference position, so it moves by at most one skin from where the list saw it; with the wall's
/// half skin, a particle left out stays clear of the wall until the list is built again.
struct WallList {
  IntView slot;                            ///< per owned particle: its entry, -1 where no wall is within reach
  IntView index;                           ///< per entry: the particle
  Kokkos::View<unsigned *, MemSpace> mask; ///< per entry: bit k where wall k is within reach
  Vec3View force, torque;                  ///< per entry: this step's force and torque of the walls on it
  /// per entry: the particle's fixed-point force on each wall (3 a wall, 0 where it does not touch)
  Kokkos::View<long long **, Kokkos::LayoutRight, MemSpace> reaction;
  int count = 0;
};

/// \brief The list's scan over the owned particles: a particle's entry is the number of listed
/// particles before it. A particle's history against a wall beyond reach is set to zero, as the
/// closing kernel does where a particle does not touch a wall; frozen particles are left out and
/// left alone (the closing kernel does not touch them either).
struct WallListScan {
  using value_type = int;
  ParticleState ps;
  ContactState cs;
  WallView walls;
  WallMotion motion;
  WallList list;
  int nWalls;
  double reach;
  KOKKOS_INLINE_FUNCTION void operator()(const int i, int &entry, const bool final) const {
    unsigned mask = 0;
    if (ps.flags(i) != kFrozen) {
      const Vec3 x = load3(ps.x, i);
      const double r = ps.radius(i);
      const int id = ps.id(i);
      for (int k = 0; k < nWalls; ++k) {
        const Wall &wall = walls(k);
        if (id < wall.idBegin || id >= wall.idEnd)
          continue;
        if (withinReach(wall, wall.point + motion.offset[k], x, r, reach))
          mask |= 1u << k;
        else if (final)
          store3(cs.wallHistory, i, k, Vec3{});
      }
    }
    if (final) {
      list.slot(i) = mask != 0 ? entry : -1;
      if (mask != 0 && entry < int(list.index.extent(0))) {
        list.index(entry) = i;
        list.mask(entry) = mask;
      }
    }
    if (mask != 0)
      ++entry;
  }
};

/// \brief Builds `list` over the owned particles for walls at their `motion` offsets (grows its
/// arrays as needed; one host round trip).
inline void buildWallList(const ParticleState &ps, const ContactState &cs, const WallView &walls,
                          const WallMotion &motion, int nWalls, double reach, WallList &list) {
  if (int(list.slot.extent(0)) < ps.nOwned)
    list.slot = IntView(Kokkos::view_alloc("icedem::wall_list_slot", Kokkos::WithoutInitializing),
                        ps.nOwned + ps.nOwned / 8 + 1);
  for (;;) {
    int total = 0;
    Kokkos::parallel_scan("icedem::wall_list", RangePolicy(0, ps.nOwned),
                          WallListScan{ps, cs, walls, motion, list, nWalls, reach}, total);
    if (total <= int(list.index.extent(0))) {
      list.count = total;
      return;
    }
    const int cap = total + total / 4 + 64;
    list.index = IntView(Kokkos::view_alloc("icedem::wall_list_index", Kokkos::WithoutInitializing), cap);
    list.mask = Kokkos::View<unsigned *, MemSpace>(
        Kokkos::view_alloc("icedem::wall_list_mask", Kokkos::WithoutInitializing), cap);
    list.force = Vec3View(Kokkos::view_alloc("icedem::wall_list_force", Kokkos::WithoutInitializing), cap);
    list.torque = Vec3View(Kokkos::view_alloc("icedem::wall_list_torque", Kokkos::WithoutInitializing), cap);
    list.reaction = Kokkos::View<long long **, Kokkos::LayoutRight, MemSpace>(
        Kokkos::view_alloc("icedem::wall_list_reaction", Kokkos::WithoutInitializing), cap, 3 * nWalls);
  }
}

/// \brief The contacts of listed particle i (at x, moving at v and w) with the walls of its entry's
/// `mask`, in wall order: each touching wall's force and torque added to fw and tw, and
/// `reaction(k, q)` called for every wall k with its fixed-point reaction q (zero where the wall
/// is not touched); the history of a wall within reach but apart is zeroed.
template <class Law, class Reaction>
KOKKOS_FORCEINLINE_FUNCTION void listedWallContacts(const ParticleState &ps, const ContactState &cs,
                                                    const WallView &walls, const ClosingSettings &s, unsigned mask,
                                                    int i, const Vec3 &x, const Vec3 &v, const Vec3 &w, Vec3 &fw,
                                                    Vec3 &tw, const Reaction &reaction) {
  const double r = ps.radius(i);
  for (int k = 0; k < s.nWalls; ++k) {
    long long q[3] = {0, 0, 0};
    if ((mask >> k) & 1u) {
      const Wall &wall = walls(k);
      const WallContact c = wallContact(wall, wall.point + s.motion.offset[k], x, r);
      if (c.overlap <= 0.0) {
        store3(cs.wallHistory, i, k, Vec3{});
      } else {
        const ContactForce cf = wallForce<Law>(s, ps, cs, i, k, c, v, w);
        fw += cf.forceOnA;
        tw += cf.torqueOnA;
        q[0] = -quantizeForce(cf.forceOnA.x);
        q[1] = -quantizeForce(cf.forceOnA.y);
        q[2] = -quantizeForce(cf.forceOnA.z);
      }
    }
    reaction(k, q);
  }
}

/// \brief The walls' forces on the listed particles: each entry's force and torque summed over its
/// walls in wall order (as the one-pass closing kernel sums them), and its reaction on every wall
/// in fixed point, for the closing kernel that follows to add up. It reads positions, velocities
/// and wall histories and writes only the list's rows and the wall histories, so it may run
/// beside the bond and contact forces.
template <class Law> struct ListedWallForces {
  ParticleState ps;
  ContactState cs;
  WallView walls;
  ClosingSettings s;
  WallList list;
  KOKKOS_INLINE_FUNCTION void operator()(const int e) const {
    const int i = list.index(e);
    Vec3 fw, tw;
    const unsigned mask = ps.flags(i) != kFrozen ? list.mask(e) : 0u;
    const Vec3 x = load3(ps.x, i), v = load3(ps.v, i), w = load3(ps.w, i);
    listedWallContacts<Law>(ps, cs, walls, s, mask, i, x, v, w, fw, tw, [&](int k, const long long *q) {
      for (int c = 0; c < 3; ++c)
        list.reaction(e, 3 * k + c) = q[c];
    });
    store3(list.force, e, fw);
    store3(list.torque, e, tw);
  }
};

/// \brief The listed wall forces as their own kernel (beside bond and contact kernels that are
/// not fused).
template <class Law>
void computeListedWallForces(Law, const ParticleState &ps, const ContactState &cs, const WallView &walls,
                             const ClosingSettings &settings, const WallList &list) {
  if (settings.nWalls > 0 && list.count > 0)
    Kokkos::parallel_for("icedem::walls", RangePolicy(0, list.count),
                         ListedWallForces<Law>{ps, cs, walls, settings, list});
}

} // namespace icedem
