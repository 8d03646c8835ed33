#pragma once
/// \brief The last kernel of a step ("icedem::water_kick" or "icedem::walls_water_kick"): per
/// particle, the water force, the wall and structure contacts, the second half kick, and the
/// displacement that the next drift will give (or, with ClosingSettings::drift, that half kick and
/// drift), all in one pass. It reduces the reaction force on every wall (3 sums per wall) and the
/// largest squared displacement since the last contact-list build that the particles will have
/// after the next drift (a maximum). The host reads this one array per step: the structure's load
/// and the rebuild decision of the next step. On a GPU the next step's bond and contact kernel
/// may already run while it does (Simulation::step, forcesAhead); such a step's teams leave their
/// sums by team for the host to add up (TeamSumsKernel), with one wall or four.
///
/// The wall forces are summed in fixed point (integers of kForceQuantum = 2^-24 N): an integer
/// sum does not depend on its order, so the load on the structure, and with it the whole
/// trajectory, is the same bit for bit on any number of threads or MPI ranks. The quantum is
/// 6e-8 N per particle contact; the largest sum it holds is 5e11 N.
///
/// Each thread reads and writes only its own particle (walls and water are one-body forces), so
/// the kick may update the velocity in the same pass without a race.
///
/// Three forms (ClosingItems). The default, the wall list (closeStepListed, "icedem::water_kick"),
/// has no wall code: the wall contacts of the particles within reach of a wall were evaluated
/// before it (WallForces.hpp), and it adds each listed particle's force, torque and reactions.
/// The other two test every particle against every wall here: one parallel_reduce over the
/// particles (closeStep; its sums a runtime-sized array), or the same over teams of particles (its
/// sums a value of fixed size).
#include "Integrate.hpp"
#include "Reduce.hpp"
#include "State.hpp"
#include "WallForces.hpp"
#include "models/WaterLaw.hpp"

#include <algorithm>
#include <cstring>
#include <type_traits>

namespace icedem {

/// \brief The closing kernel's sums (3 fixed-point force sums a wall, then the largest squared
/// displacement as the bits of a non-negative double): empty, and two of them joined.
KOKKOS_INLINE_FUNCTION void closingSumsInit(long long *v, unsigned count) {
  for (unsigned k = 0; k < count; ++k)
    v[k] = 0;
}
KOKKOS_INLINE_FUNCTION void closingSumsJoin(ICEDEM_JOIN_QUALIFIER long long *dst,
                                            const ICEDEM_JOIN_QUALIFIER long long *src, unsigned count) {
  for (unsigned k = 0; k + 1 < count; ++k)
    dst[k] += src[k];
  const unsigned last = count - 1;
  if (src[last] > dst[last])
    dst[last] = src[last];
}

/// \brief The closing reduction's end (its functor's `final`, run once on the reduced sums): the
/// largest squared displacement's bits copied to ClosingSettings::displacementCopy where set.
KOKKOS_INLINE_FUNCTION void closingSumsFinal(const ClosingSettings &s, const long long *v, unsigned count) {
  if (s.displacementCopy != nullptr)
    *s.displacementCopy = v[count - 1];
}

/// \brief Where a particle's share of the closing kernel's sums goes: into the reduction's
/// running value. Each wall it touches adds its reaction once; the displacement is a maximum.
struct ReduceSink {
  long long *out;
  unsigned last;
  KOKKOS_INLINE_FUNCTION void wall(int k, long long fx, long long fy, long long fz) const {
    out[3 * k + 0] += fx;
    out[3 * k + 1] += fy;
    out[3 * k + 2] += fz;
  }
  KOKKOS_INLINE_FUNCTION void displacement(long long d2) const {
    if (d2 > out[last])
      out[last] = d2;
  }
};

/// \brief Where the closing work puts a particle's new motion: back into the state's own x, v and
/// w, only what changes (and f and t where ClosingSettings::storeForces).
struct InPlaceMotion {
  static constexpr bool kEvery = false;
  KOKKOS_INLINE_FUNCTION const Vec3View &xs(const ParticleState &ps) const { return ps.x; }
  KOKKOS_INLINE_FUNCTION const Vec3View &vs(const ParticleState &ps) const { return ps.v; }
  KOKKOS_INLINE_FUNCTION const Vec3View &ws(const ParticleState &ps) const { return ps.w; }
  KOKKOS_INLINE_FUNCTION void still(const ParticleState &, int) const {}
};

/// \brief A folded step's closing (Simulation::step, forcesAhead): every particle's new position,
/// velocity and angular velocity go to buffers beside the state's (kEvery: a particle that does
/// not move is copied), which the host then swaps with the state's, so that the bond and contact
/// kernel launched ahead may close the particles without a wall-list entry while its other items
/// still read the state's x, v and w; the closing kernel of the listed particles
/// (ListedFoldClosing) closes the rest. f and t keep the bond and contact kernel's forces. `flag`:
/// a word in device memory into which the particles closed by the bond and contact kernel gather,
/// as a maximum, the bits of every squared displacement above `limitBits` (half the skin,
/// squared): a rebuild is due, which is all that the host and the next kernel's guard ask of them.
struct FoldedMotion {
  static constexpr bool kEvery = true;
  Vec3View x, v, w;
  IntView slot; ///< the wall list's entry of each particle, -1 where none (empty: no particle listed)
  long long *flag = nullptr;
  long long limitBits = 0;
  KOKKOS_INLINE_FUNCTION bool active() const { return flag != nullptr; }
  /// Whether the bond and contact kernel closes particle i: it has no wall-list entry.
  KOKKOS_INLINE_FUNCTION bool closesInForces(int i) const { return slot.extent(0) == 0 || slot(i) < 0; }
  KOKKOS_INLINE_FUNCTION const Vec3View &xs(const ParticleState &) const { return x; }
  KOKKOS_INLINE_FUNCTION const Vec3View &vs(const ParticleState &) const { return v; }
  KOKKOS_INLINE_FUNCTION const Vec3View &ws(const ParticleState &) const { return w; }
  /// A particle that does not move: its x, v and w as they are.
  KOKKOS_INLINE_FUNCTION void still(const ParticleState &ps, int i) const {
    store3(x, i, load3(ps.x, i));
    store3(v, i, load3(ps.v, i));
    store3(w, i, load3(ps.w, i));
  }
};

/// \brief The sink of a particle closed by the bond and contact kernel (FoldedMotion): no wall
/// reactions, and its squared displacement gathered into the flag only where it exceeds the limit.
struct FoldedSink {
  long long *flag;
  long long limitBits;
  KOKKOS_INLINE_FUNCTION void wall(int, long long, long long, long long) const {}
  KOKKOS_INLINE_FUNCTION void displacement(long long d2) const {
    if (d2 > limitBits)
      Kokkos::atomic_fetch_max(flag, d2);
  }
};

/// \brief The wall contacts of a particle without a wall-list entry: none.
struct NoWallContacts {
  KOKKOS_INLINE_FUNCTION void operator()(const Vec3 &, const Vec3 &, const Vec3 &, Vec3 &, Vec3 &) const {}
};

/// \brief The closing kernel's work on particle i (its bond and contact force and torque in f
/// and t): its water force, the walls' force and torque that `walls(x, v, w, fw, tw)` adds to fw
/// and tw (called where there are walls), the second half kick, and the next drift's displacement
/// into `sink`; the new motion goes where `out` puts it (InPlaceMotion; FoldedMotion, with the
/// kick and the drift).
template <class Walls, class Sink, class Out>
KOKKOS_FORCEINLINE_FUNCTION void closeParticle(const ParticleState &ps, const ClosingSettings &s, const int i,
                                               const Sink &sink, const Walls &walls, const Out &out) {
  const int flag = ps.flags(i);
  if (flag == kFrozen) {
    if constexpr (Out::kEvery)
      out.still(ps, i);
    return; // no forces, no motion: nothing on a wall, no displacement
  }
  const Vec3 x = load3(ps.x, i);
  Vec3 v = load3(ps.v, i), w = load3(ps.w, i);
  Vec3 f = load3(ps.f, i), t = load3(ps.t, i);
  // The arithmetic below rounds each product and sum on its own (mulRn, addRn, and the kicks and
  // drift of Integrate.hpp): the bond and contact kernel launched ahead runs it too (FoldedMotion),
  // and the drift kernel the same kick and drift, with the closing kernel's bits.
  if (s.water && flag == kFree) {
    const WaterForce wf = waterForce(s.waterLaw, x, v, w, ps.radius(i));
    f = addRn(f, wf.force);
    t = addRn(t, wf.torque);
  }
  if (s.nWalls > 0) {
    Vec3 fw, tw;
    walls(x, v, w, fw, tw);
    f = addRn(f, fw);
    t = addRn(t, tw);
  }
  if (!Out::kEvery && s.storeForces) {
    store3(ps.f, i, f);
    store3(ps.t, i, t);
  }

  // Second half kick, then the position the next drift gives (the same arithmetic as
  // integrateDrift), for the rebuild test of the next step; with s.drift, that drift itself.
  Vec3 xNext = x;
  if (flag == kFree) {
    const double invM = 1.0 / ps.mass(i), invI = 1.0 / ps.inertia(i);
    const double halfDt = mulRn(0.5, s.dt), halfDtInvI = mulRn(halfDt, invI);
    if (s.kick) {
      v = kickVelocity(v, halfDt, invM, f, s.gravity);
      w = kickSpin(w, halfDtInvI, t);
    }
    if (s.drift) {
      v = kickVelocity(v, halfDt, invM, f, s.gravity);
      w = kickSpin(w, halfDtInvI, t);
      xNext = driftPosition(x, s.dt, v);
      store3(out.xs(ps), i, xNext);
    } else {
      xNext = driftPosition(x, s.dt, kickVelocity(v, halfDt, invM, f, s.gravity));
    }
    if (s.kick) {
      store3(out.vs(ps), i, v);
      store3(out.ws(ps), i, w);
    }
  } else if (flag == kDriven) {
    xNext = driftPosition(x, s.dt, s.driveVelocity);
    if (s.drift) {
      store3(out.vs(ps), i, s.driveVelocity);
      store3(out.ws(ps), i, Vec3{});
      store3(out.xs(ps), i, xNext);
    }
  } else if constexpr (Out::kEvery) {
    out.still(ps, i); // fixed
  }
  const Vec3 d = xNext - load3(ps.xRef, i);
  sink.displacement(doubleBits(dotRn(d, d)));
}

template <class Law> struct ClosingKernel {
  /// 3 force sums per wall in fixed point, then the largest squared displacement as the bits of
  /// a non-negative double.
  using value_type = long long[];
  unsigned value_count; ///< 3 per wall + 1
  ParticleState ps;
  ContactState cs;
  WallView walls;
  ClosingSettings s;

  KOKKOS_INLINE_FUNCTION void init(value_type v) const { closingSumsInit(v, value_count); }
  KOKKOS_INLINE_FUNCTION void join(ICEDEM_JOIN_QUALIFIER value_type dst,
                                   const ICEDEM_JOIN_QUALIFIER value_type src) const {
    closingSumsJoin(dst, src, value_count);
  }
  KOKKOS_INLINE_FUNCTION void final(value_type v) const { closingSumsFinal(s, v, value_count); }
  KOKKOS_INLINE_FUNCTION static long long quantize(double f) { return quantizeForce(f); }
  KOKKOS_INLINE_FUNCTION void operator()(const int i, value_type out) const {
    particle(i, ReduceSink{out, value_count - 1});
  }
  KOKKOS_INLINE_FUNCTION void particle(const int i, const ReduceSink &sink) const {
    closeParticle(
        ps, s, i, sink,
        [&](const Vec3 &x, const Vec3 &v, const Vec3 &w, Vec3 &fw, Vec3 &tw) {
          const double r = ps.radius(i);
          const int id = ps.id(i);
          for (int k = 0; k < s.nWalls; ++k) {
            const Wall &wall = walls(k); // by reference: the profile stays in memory, not in registers
            if (id < wall.idBegin || id >= wall.idEnd)
              continue;
            const WallContact c = wallContact(wall, wall.point + s.motion.offset[k], x, r);
            if (c.overlap <= 0.0) {
              store3(cs.wallHistory, i, k, Vec3{});
              continue;
            }
            const ContactForce cf = wallForce<Law>(s, ps, cs, i, k, c, v, w);
            fw += cf.forceOnA;
            tw += cf.torqueOnA;
            sink.wall(k, -quantize(cf.forceOnA.x), -quantize(cf.forceOnA.y), -quantize(cf.forceOnA.z));
          }
        },
        InPlaceMotion{});
  }
};

/// \brief A listed particle's wall force, torque and reactions as the wall list's kernel left
/// them in its entry e (ListedWallForces ran before the closing kernel).
struct ListedEntryRead {
  template <class Sink>
  KOKKOS_INLINE_FUNCTION void operator()(const ParticleState &, const ClosingSettings &s, const WallList &list, int,
                                         int e, const Vec3 &, const Vec3 &, const Vec3 &, Vec3 &fw, Vec3 &tw,
                                         const Sink &sink) const {
    fw = load3(list.force, e);
    tw = load3(list.torque, e);
    for (int k = 0; k < s.nWalls; ++k)
      sink.wall(k, list.reaction(e, 3 * k), list.reaction(e, 3 * k + 1), list.reaction(e, 3 * k + 2));
  }
};

/// \brief A listed particle's wall contacts evaluated here, as ListedWallForces evaluates them
/// (listedWallContacts, the walls of entry e's mask), for a step whose bond and contact kernel ran
/// before the structure had moved (Simulation::step, forcesAhead).
template <class Law> struct ListedEntryContacts {
  ContactState cs;
  WallView walls;
  template <class Sink>
  KOKKOS_INLINE_FUNCTION void operator()(const ParticleState &ps, const ClosingSettings &s, const WallList &list, int i,
                                         int e, const Vec3 &x, const Vec3 &v, const Vec3 &w, Vec3 &fw, Vec3 &tw,
                                         const Sink &sink) const {
    listedWallContacts<Law>(ps, cs, walls, s, list.mask(e), i, x, v, w, fw, tw,
                            [&](int k, const long long *q) { sink.wall(k, q[0], q[1], q[2]); });
  }
};

/// \brief The closing kernel of the wall list over all particles, without a wall test: water, the
/// wall force, torque and reactions of the particle's list entry (`Entry`: read from the entry,
/// ListedEntryRead, "icedem::water_kick"; or evaluated here, ListedEntryContacts,
/// "icedem::listed_walls_water_kick"), the kick; the same sums as ClosingKernel (3 a wall, then the
/// largest squared displacement), and with either entry the same bits.
template <class Entry> struct ListedClosing {
  using value_type = long long[];
  unsigned value_count; ///< 3 per wall + 1
  ParticleState ps;
  ClosingSettings s;
  WallList list;
  Entry entry;
  KOKKOS_INLINE_FUNCTION void init(value_type v) const { closingSumsInit(v, value_count); }
  KOKKOS_INLINE_FUNCTION void join(ICEDEM_JOIN_QUALIFIER value_type dst,
                                   const ICEDEM_JOIN_QUALIFIER value_type src) const {
    closingSumsJoin(dst, src, value_count);
  }
  KOKKOS_INLINE_FUNCTION void final(value_type v) const { closingSumsFinal(s, v, value_count); }
  KOKKOS_INLINE_FUNCTION void operator()(const int i, value_type out) const {
    particle(i, ReduceSink{out, value_count - 1});
  }
  KOKKOS_INLINE_FUNCTION void particle(const int i, const ReduceSink &sink) const {
    closeParticle(
        ps, s, i, sink,
        [&](const Vec3 &x, const Vec3 &v, const Vec3 &w, Vec3 &fw, Vec3 &tw) {
          const int e = list.slot(i);
          if (e >= 0)
            entry(ps, s, list, i, e, x, v, w, fw, tw, sink);
        },
        InPlaceMotion{});
  }
};
/// The wall list's closing kernel after the listed wall forces ("icedem::water_kick").
using ListedClosingKernel = ListedClosing<ListedEntryRead>;
/// The wall list's closing kernel with the listed wall contacts in it ("icedem::listed_walls_water_kick").
template <class Law> using ListedWallsClosingKernel = ListedClosing<ListedEntryContacts<Law>>;

/// \brief The closing kernel of a folded step ("icedem::listed_close"): the bond and contact kernel
/// launched ahead has closed every particle without a wall-list entry (FoldedMotion), and this
/// kernel closes the listed ones, its items the list's entries: their wall contacts evaluated here
/// (ListedEntryContacts, as ListedWallsClosingKernel, whose sums it keeps), water and the kick,
/// into the folded buffers. Its last item takes the flag that the bond and contact kernel gathered
/// (`gathered`) as its displacement. The same wall sums as the closing kernels over every particle,
/// and a largest displacement above half the skin exactly where theirs is.
template <class Law> struct ListedFoldClosing : ListedWallsClosingKernel<Law> {
  using Base = ListedWallsClosingKernel<Law>;
  using typename Base::value_type;
  FoldedMotion out;
  const long long *gathered = nullptr;
  KOKKOS_INLINE_FUNCTION void operator()(const int e, value_type sums) const {
    particle(e, ReduceSink{sums, this->value_count - 1});
  }
  KOKKOS_INLINE_FUNCTION void particle(const int e, const ReduceSink &sink) const {
    if (e == this->list.count) {
      sink.displacement(*gathered);
      return;
    }
    const int i = this->list.index(e);
    const auto wallContacts = [&](const Vec3 &x, const Vec3 &v, const Vec3 &w, Vec3 &fw, Vec3 &tw) {
      this->entry(this->ps, this->s, this->list, i, e, x, v, w, fw, tw, sink);
    };
    closeParticle(this->ps, this->s, i, sink, wallContacts, out);
  }
};

/// \brief The closing kernel's sums as a value of a size fixed at compile time (N = 3 per wall
/// + 1), for ClosingItems::ReduceTeams.
template <int N> struct FixedClosingSums { long long v[N]; };

/// \brief The closing kernel as a team reduction (ClosingItems::ReduceTeams): the same
/// per-particle work and the same fixed-size sums, the particles cut into teams. Kokkos 3.4
/// reduces a RangePolicy's values through shared memory whatever their type and gives it at most
/// as many blocks as a block has threads; a TeamPolicy's values of static size it joins by warp
/// shuffles, over as many blocks as the league has teams. Each thread sums the particles
/// base + rank, base + rank + size, ... of its team's run of `perTeam`. `Inner` is the per-particle
/// kernel (ClosingKernel, or ListedClosingKernel after the listed wall forces).
template <class Inner, int N> struct TeamClosingKernel {
  using value_type = FixedClosingSums<N>;
  using Policy = Kokkos::TeamPolicy<ExecSpace, LightWeight>;
  Inner k;
  int n, perTeam;
  KOKKOS_INLINE_FUNCTION void init(value_type &sums) const { closingSumsInit(sums.v, N); }
  KOKKOS_INLINE_FUNCTION void join(ICEDEM_JOIN_QUALIFIER value_type &dst,
                                   const ICEDEM_JOIN_QUALIFIER value_type &src) const {
    closingSumsJoin(dst.v, src.v, N);
  }
  KOKKOS_INLINE_FUNCTION void final(value_type &sums) const { closingSumsFinal(k.s, sums.v, N); }
  KOKKOS_INLINE_FUNCTION void operator()(const typename Policy::member_type &team, value_type &sums) const {
    const int b = team.league_rank() * perTeam, e = b + perTeam < n ? b + perTeam : n;
    for (int i = b + team.team_rank(); i < e; i += team.team_size())
      k.particle(i, ReduceSink{sums.v, N - 1});
  }
};

/// \brief Where the closing kernel's teams leave their sums instead of one reduction: each team's
/// N values (3 a wall, then the largest squared displacement's bits) in row league_rank of `rows`
/// (host-readable), for the host to add up (integers: exact in any order), and the displacement
/// also as a maximum into `largest` (device memory, zero beforehand), which the next step's
/// kernel launched ahead tests (RebuildGuard).
struct TeamSums {
  long long *rows = nullptr;
  long long *largest = nullptr;
};

/// \brief The closing kernel over teams with its sums left per team (TeamSums): a team's
/// particles as TeamClosingKernel takes them (`k`); each team joins its threads' sums (a team
/// reduction per value, integers and a maximum) and its first thread writes them. No block waits
/// for another, as the last block of one reduction over all teams does.
template <class Inner, int N> struct TeamSumsKernel {
  using Teams = TeamClosingKernel<Inner, N>;
  using Policy = typename Teams::Policy;
  Teams k;
  TeamSums out;
  KOKKOS_INLINE_FUNCTION void operator()(const typename Policy::member_type &team) const {
    FixedClosingSums<N> sums;
    k.init(sums);
    k(team, sums);
    for (int c = 0; c + 1 < N; ++c)
      team.team_reduce(Kokkos::Sum<long long>(sums.v[c]));
    team.team_reduce(Kokkos::Max<long long>(sums.v[N - 1]));
    if (team.team_rank() == 0) {
      long long *row = out.rows + size_t(team.league_rank()) * N;
      for (int c = 0; c < N; ++c)
        row[c] = sums.v[c];
      Kokkos::atomic_fetch_max(out.largest, sums.v[N - 1]);
    }
  }
};

/// \brief The closing sums (3 nWalls + 1 values) from the `league` rows of TeamSums::rows.
inline void joinTeamSums(const long long *rows, int league, int count, long long *sums) {
  closingSumsInit(sums, unsigned(count));
  for (int t = 0; t < league; ++t)
    closingSumsJoin(sums, rows + size_t(t) * count, unsigned(count));
}

/// \brief The team reduction's cut: `size` threads a team and `perTeam` particles a team. On a GPU
/// one particle a thread in teams of 64 threads (10 137 particles on 159 blocks, where the
/// RangePolicy reduction takes 40 of 256), until the league reaches 1024 teams; beyond that each
/// team takes more particles. On a CPU a team is one thread, 256 particles at a time.
struct ClosingTeams {
  int size, perTeam, league;
};
inline ClosingTeams closingTeamsFor(int n, bool device) {
  if (!device)
    return {1, 256, std::max(1, (n + 255) / 256)};
  constexpr int kSize = 64, kMaxLeague = 1024;
  const int per = std::max(1, (n + kSize * kMaxLeague - 1) / (kSize * kMaxLeague)) * kSize;
  return {kSize, per, std::max(1, (n + per - 1) / per)};
}

/// \brief Memory that the device writes and the host reads without a copy, for the closing sums:
/// on CUDA page-locked host memory, into which the reduction's last block writes them (no copy and
/// no wait at the launch: the host waits for the kernel when it needs them); on a host backend the
/// host's memory.
#if defined(KOKKOS_ENABLE_CUDA)
using SumsSpace = Kokkos::CudaHostPinnedSpace;
#else
using SumsSpace = Kokkos::HostSpace;
#endif

/// \brief Where the closing sums go: host memory, the launch returning once the kernel has
/// finished and its sums are copied there; or SumsSpace memory (`InPlace`), which the reduction's
/// last block writes directly, the launch returning at once (the host reads them once it has
/// waited for the kernel).
enum class SumsDelivery { Copied, InPlace };

/// \brief The closing reduction of per-particle kernel `k` (ClosingKernel or
/// ListedClosingKernel, its sums 3 a wall + 1) under `label`, into the 3 nWalls + 1 integers at
/// `sums` (delivered as `delivery` says): over teams with its sums a value of fixed size where
/// `teams` is set and the walls are 1 (a single structure) or 4 (a four-leg jacket or four single
/// structures as a batch), otherwise one RangePolicy reduction of a runtime-sized array. The same
/// integers either way. Delivered in place with `teamSums` set and over teams (then on every
/// backend), the teams leave their sums in its rows instead (TeamSumsKernel; `sums` is not
/// written): returns the teams, whose rows joinTeamSums adds up, and 0 otherwise.
template <class Inner>
int reduceClosing(const char *label, const Inner &k, int nOwned, int nWalls, bool teams, long long *sums,
                  SumsDelivery delivery, const TeamSums &teamSums = {}) {
  using Unmanaged = Kokkos::MemoryTraits<Kokkos::Unmanaged>;
  const bool inPlace = delivery == SumsDelivery::InPlace;
  int league = 0;
  const auto overTeams = [&](auto n) {
    constexpr int N = decltype(n)::value;
    using Kernel = TeamClosingKernel<Inner, N>;
    const ClosingTeams cut = closingTeamsFor(nOwned, kDeviceMemory);
    const typename Kernel::Policy policy(cut.league, cut.size);
    if (inPlace && teamSums.rows != nullptr) {
      Kokkos::parallel_for(label, policy, TeamSumsKernel<Inner, N>{Kernel{k, nOwned, cut.perTeam}, teamSums});
      league = cut.league;
    } else if (inPlace) {
      const Kokkos::View<FixedClosingSums<N>, SumsSpace, Unmanaged> out(reinterpret_cast<FixedClosingSums<N> *>(sums));
      Kokkos::parallel_reduce(label, policy, Kernel{k, nOwned, cut.perTeam}, out);
    } else {
      FixedClosingSums<N> out;
      Kokkos::parallel_reduce(label, policy, Kernel{k, nOwned, cut.perTeam}, out);
      for (int c = 0; c < N; ++c)
        sums[c] = out.v[c];
    }
  };
  // Sums left per team (TeamSums) go over teams on every backend.
  const bool byTeams = teams || (inPlace && teamSums.rows != nullptr);
  if (byTeams && nWalls == 1)
    overTeams(std::integral_constant<int, 4>{});
  else if (byTeams && nWalls == 4)
    overTeams(std::integral_constant<int, 13>{});
  else if (inPlace)
    Kokkos::parallel_reduce(label, RangePolicy(0, nOwned), k,
                            Kokkos::View<long long *, SumsSpace, Unmanaged>(sums, 3 * nWalls + 1));
  else
    Kokkos::parallel_reduce(label, RangePolicy(0, nOwned), k, sums);
  return league;
}

/// \brief Runs the closing kernel. `sums` (delivered as `delivery` says) receives 3 fixed-point
/// force sums per wall (units of kForceQuantum), then the bits of the largest squared displacement
/// since the last build that the next drift will give (bitsDouble turns them back). `form` is
/// ClosingItems::Reduce or ClosingItems::ReduceTeams (the same sums as a fixed-size value reduced
/// over teams, with one wall or four; otherwise as Reduce): the same integers either way.
template <class Law>
int closeStep(Law, const ParticleState &ps, const ContactState &cs, const WallView &walls,
              const ClosingSettings &settings, ClosingItems form, long long *sums,
              SumsDelivery delivery = SumsDelivery::Copied, const TeamSums &teamSums = {}) {
  const ClosingKernel<Law> k{unsigned(3 * settings.nWalls + 1), ps, cs, walls, settings};
  return reduceClosing("icedem::walls_water_kick", k, ps.nOwned, settings.nWalls, form == ClosingItems::ReduceTeams,
                       sums, delivery, teamSums);
}

/// \brief The closing kernel of the wall list with the listed wall contacts in it
/// ("icedem::listed_walls_water_kick"): the same integers in `sums` (delivered as `delivery` says)
/// as closeStepListed after the listed wall forces. On a GPU the team reduction where the walls
/// are 1 or 4.
template <class Law>
int closeStepListedWalls(Law, const ParticleState &ps, const ContactState &cs, const WallView &walls,
                         const ClosingSettings &settings, const WallList &list, long long *sums,
                         SumsDelivery delivery = SumsDelivery::Copied, const TeamSums &teamSums = {}) {
  const ListedWallsClosingKernel<Law> k{unsigned(3 * settings.nWalls + 1), ps, settings, list,
                                        ListedEntryContacts<Law>{cs, walls}};
  return reduceClosing("icedem::listed_walls_water_kick", k, ps.nOwned, settings.nWalls, kDeviceMemory, sums, delivery,
                       teamSums);
}

/// \brief The closing kernel of a folded step (ListedFoldClosing, "icedem::listed_close"): the listed
/// particles of `list` (empty where there are no walls) closed into `out`, and the flag at
/// `gathered` taken in; `list.count + 1` items. The same wall sums in `sums` (delivered as
/// `delivery` says) as closeStepListedWalls; on a GPU the team reduction where the walls are 1 or 4.
template <class Law>
int closeStepFolded(Law, const ParticleState &ps, const ContactState &cs, const WallView &walls,
                    const ClosingSettings &settings, const WallList &list, const FoldedMotion &out,
                    const long long *gathered, long long *sums, SumsDelivery delivery = SumsDelivery::Copied,
                    const TeamSums &teamSums = {}) {
  const ListedFoldClosing<Law> k{
      {unsigned(3 * settings.nWalls + 1), ps, settings, list, ListedEntryContacts<Law>{cs, walls}}, out, gathered};
  return reduceClosing("icedem::listed_close", k, list.count + 1, settings.nWalls, kDeviceMemory, sums, delivery,
                       teamSums);
}

/// \brief The closing kernel after the listed wall forces (ClosingItems::WallList,
/// "icedem::water_kick"): over all particles without the wall code, adding up the listed
/// reactions; the same integers in `sums` as closeStep. On a GPU the team reduction where the
/// walls are 1 or 4.
inline int closeStepListed(const ParticleState &ps, const ClosingSettings &settings, const WallList &list,
                           long long *sums, SumsDelivery delivery = SumsDelivery::Copied,
                           const TeamSums &teamSums = {}) {
  const ListedClosingKernel k{unsigned(3 * settings.nWalls + 1), ps, settings, list, ListedEntryRead{}};
  return reduceClosing("icedem::water_kick", k, ps.nOwned, settings.nWalls, kDeviceMemory, sums, delivery, teamSums);
}

} // namespace icedem
