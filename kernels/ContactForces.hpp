#pragma once
/// \brief Particle-particle contact forces over the candidate list, gathered per particle
/// (kernel "icedem::contacts"); pairs joined by an intact bond are skipped. Writes f and t: the
/// particle's bond forces (its rows, summed in slot order) plus its contact forces.
#include "BondForces.hpp"
#include "State.hpp"
#include "models/ContactLaw.hpp"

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

/// \brief The contact of particle i with the candidate in its slot s (device code): writes the
/// slot's new tangential history and, when the pair touches, the force and torque on i (true).
template <class Law>
KOKKOS_INLINE_FUNCTION bool slotContact(const ParticleState &ps, const BondState &bs, const ContactState &cs,
                                        const ContactLaw &law, double dt, int i, int s, Vec3 &f, Vec3 &t) {
  const int j = cs.partner(i, s);
  if (intactBondBetween(bs, i, j)) {
    store3(cs.history, i, s, Vec3{});
    return false;
  }
  const bool iIsA = ps.id(i) < ps.id(j);
  bool touching = false;
  const ContactForce r = iIsA ? pairContact<Law>(ps, law, i, j, load3(cs.history, i, s), dt, touching)
                              : pairContact<Law>(ps, law, j, i, load3(cs.history, i, s), dt, touching);
  store3(cs.history, i, s, r.history);
  if (!touching)
    return false;
  f = iIsA ? r.forceOnA : -r.forceOnA; // the exact negation: adding it is subtracting forceOnA
  t = iIsA ? r.torqueOnA : r.torqueOnB;
  return true;
}

/// \brief Lanes of the vector that evaluates one particle's contacts (KernelItems::Slot), and the
/// particles of a team: 16 on a GPU (LayoutLeft rows), 1 on host threads, whose teams are threads.
constexpr int kContactLanes = 8;
constexpr int kContactTeam = std::is_same_v<Kokkos::View<int **, MemSpace>::array_layout, Kokkos::LayoutLeft> ? 16 : 1;

/// \brief Contact forces of every owned particle (kernel "icedem::contacts"): the particle's bond
/// rows summed in slot order, then its touching candidates in slot order, into f and t. With
/// KernelItems::Particle an item is a particle; with KernelItems::Slot a particle's candidates are
/// evaluated kContactLanes at a time by the lanes of a vector, each lane leaving its force in the
/// team's scratch, and the first lane adds them in slot order: the same sums in the same order,
/// so the same bits.
template <class Law>
void computeContactForces(Law, const ParticleState &ps, const BondState &bs, const ContactState &cs,
                          const ContactLaw &law, double dt, KernelItems items) {
  const int cap = cs.capacity, n = ps.nOwned;
  if (items == KernelItems::Slot) {
    using Team = Kokkos::TeamPolicy<ExecSpace>;
    using Scratch = Kokkos::View<double *, ExecSpace::scratch_memory_space, Kokkos::MemoryUnmanaged>;
    constexpr int kEntry = 7; // force, torque, touching
    const int entries = kContactTeam * kContactLanes * kEntry;
    const Team policy = Team((n + kContactTeam - 1) / kContactTeam, kContactTeam, kContactLanes)
                            .set_scratch_size(0, Kokkos::PerTeam(Scratch::shmem_size(entries)));
    Kokkos::parallel_for(
        "icedem::contacts", policy, KOKKOS_LAMBDA(const Team::member_type &m) {
          const Scratch scratch(m.team_scratch(0), entries);
          const int i = m.league_rank() * kContactTeam + m.team_rank();
          if (i >= n)
            return;
          double *const mine = &scratch(m.team_rank() * kContactLanes * kEntry);
          if (ps.flags(i) == kFrozen) { // a finished batch case: no forces
            Kokkos::single(Kokkos::PerThread(m), [&] {
              store3(ps.f, i, Vec3{});
              store3(ps.t, i, Vec3{});
            });
            return;
          }
          Vec3 fb, tb, f, t;
          gatherBondForces(bs, i, fb, tb);
          const int count = cs.count(i) < cap ? cs.count(i) : cap;
          for (int base = 0; base < count; base += kContactLanes) {
            Kokkos::parallel_for(Kokkos::ThreadVectorRange(m, kContactLanes), [&](const int lane) {
              double *const e = mine + lane * kEntry;
              Vec3 fc, tc;
              const bool on = base + lane < count && slotContact<Law>(ps, bs, cs, law, dt, i, base + lane, fc, tc);
              e[0] = fc.x;
              e[1] = fc.y;
              e[2] = fc.z;
              e[3] = tc.x;
              e[4] = tc.y;
              e[5] = tc.z;
              e[6] = on ? 1.0 : 0.0;
            });
            Kokkos::single(Kokkos::PerThread(m), [&] {
              for (int lane = 0; lane < kContactLanes && base + lane < count; ++lane) {
                const double *const e = mine + lane * kEntry;
                if (e[6] != 0.0) {
                  f += Vec3{e[0], e[1], e[2]};
                  t += Vec3{e[3], e[4], e[5]};
                }
              }
            });
          }
          Kokkos::single(Kokkos::PerThread(m), [&] {
            store3(ps.f, i, fb + f);
            store3(ps.t, i, tb + t);
          });
        });
    return;
  }
  Kokkos::parallel_for(
      "icedem::contacts", RangePolicy(0, n), KOKKOS_LAMBDA(const int i) {
        Vec3 fb, tb, f, t;
        if (ps.flags(i) == kFrozen) { // a finished batch case: no forces
          store3(ps.f, i, f);
          store3(ps.t, i, t);
          return;
        }
        gatherBondForces(bs, i, fb, tb);
        const int count = cs.count(i) < cap ? cs.count(i) : cap;
        for (int s = 0; s < count; ++s) {
          Vec3 fc, tc;
          if (slotContact<Law>(ps, bs, cs, law, dt, i, s, fc, tc)) {
            f += fc;
            t += tc;
          }
        }
        store3(ps.f, i, fb + f);
        store3(ps.t, i, tb + t);
      });
}

} // namespace icedem
