#pragma once
/// \brief Device side of the MPI domain decomposition: particles packed into flat records of
/// doubles (to migrate them or to write a checkpoint), records unpacked into the state arrays,
/// partner ids turned back into local indices, and the per-step ghost update (position,
/// velocity and spin of the particles another rank reads).
///
/// A record holds the particle (x, v, w, f, t, x_ref, radius, mass, inertia, id, flags), its bond
/// rows with the partner's id, its contact rows (count, then partner id and tangential history
/// per slot) and its wall histories. A ghost's record is the same with no bond or contact rows.
#include "State.hpp"

namespace icedem {

/// \brief Where each field sits in a record.
struct RecordLayout {
  int bondCap = 0, contactCap = 0, wallSlots = 0;
  static constexpr int kHead = 23;       ///< x v w f t x_ref (18), radius mass inertia id flags
  static constexpr int kBondStride = 10; ///< partner id, intact, rest length, shear 3, bending 3, twist
  KOKKOS_INLINE_FUNCTION int bond(int s) const { return kHead + kBondStride * s; }
  KOKKOS_INLINE_FUNCTION int contactCount() const { return kHead + kBondStride * bondCap; }
  KOKKOS_INLINE_FUNCTION int contact(int s) const { return contactCount() + 1 + 4 * s; }
  KOKKOS_INLINE_FUNCTION int wall(int k) const { return contact(contactCap) + 3 * k; }
  KOKKOS_INLINE_FUNCTION int length() const { return wall(wallSlots); }
};

using RecordView = Kokkos::View<double **, Kokkos::LayoutRight, MemSpace>;

/// \brief Doubles per particle of the per-step ghost update: position, velocity, spin.
constexpr int kGhostState = 9;

/// \brief The indices 0 .. n-1 (kernel "icedem::halo_iota").
inline IntView firstIndices(int n) {
  IntView all("icedem::haloIndices", n);
  Kokkos::parallel_for(
      "icedem::halo_iota", RangePolicy(0, n), KOKKOS_LAMBDA(const int k) { all(k) = k; });
  return all;
}

/// \brief Records of particles `from(k)` (kernel "icedem::halo_pack_records"); bond partners as ids.
inline void packRecords(const ParticleState &ps, const BondState &bs, const ContactState &cs, const RecordLayout &L,
                        const IntView &from, const RecordView &out) {
  Kokkos::parallel_for(
      "icedem::halo_pack_records", RangePolicy(0, int(from.extent(0))), KOKKOS_LAMBDA(const int k) {
        const int i = from(k);
        for (int d = 0; d < 3; ++d) {
          out(k, d) = ps.x(i, d);
          out(k, 3 + d) = ps.v(i, d);
          out(k, 6 + d) = ps.w(i, d);
          out(k, 9 + d) = ps.f(i, d);
          out(k, 12 + d) = ps.t(i, d);
          out(k, 15 + d) = ps.xRef(i, d);
        }
        out(k, 18) = ps.radius(i);
        out(k, 19) = ps.mass(i);
        out(k, 20) = ps.inertia(i);
        out(k, 21) = ps.id(i);
        out(k, 22) = ps.flags(i);
        for (int s = 0; s < L.bondCap; ++s) {
          const int b = L.bond(s);
          const int j = bs.partner(i, s);
          out(k, b) = j < 0 ? -1.0 : double(ps.id(j));
          out(k, b + 1) = bs.intact(i, s);
          out(k, b + 2) = bs.restLength(i, s);
          for (int d = 0; d < 3; ++d) {
            out(k, b + 3 + d) = bs.shear(i, s, d);
            out(k, b + 6 + d) = bs.bending(i, s, d);
          }
          out(k, b + 9) = bs.twist(i, s);
        }
        out(k, L.contactCount()) = cs.count(i);
        for (int s = 0; s < L.contactCap; ++s) {
          const int c = L.contact(s);
          out(k, c) = cs.partnerId(i, s);
          for (int d = 0; d < 3; ++d)
            out(k, c + 1 + d) = cs.history(i, s, d);
        }
        for (int w = 0; w < L.wallSlots; ++w)
          for (int d = 0; d < 3; ++d)
            out(k, L.wall(w) + d) = cs.wallHistory(i, w, d);
      });
}

/// \brief Fills particle k of the state from record k, bond and contact partners left as ids
/// (kernel "icedem::halo_unpack_records").
inline void unpackRecords(const RecordView &in, const RecordLayout &L, const ParticleState &ps, const BondState &bs,
                          const ContactState &cs) {
  Kokkos::parallel_for(
      "icedem::halo_unpack_records", RangePolicy(0, ps.n), KOKKOS_LAMBDA(const int k) {
        for (int d = 0; d < 3; ++d) {
          ps.x(k, d) = in(k, d);
          ps.v(k, d) = in(k, 3 + d);
          ps.w(k, d) = in(k, 6 + d);
          ps.f(k, d) = in(k, 9 + d);
          ps.t(k, d) = in(k, 12 + d);
          ps.xRef(k, d) = in(k, 15 + d);
        }
        ps.radius(k) = in(k, 18);
        ps.mass(k) = in(k, 19);
        ps.inertia(k) = in(k, 20);
        ps.id(k) = int(in(k, 21));
        ps.flags(k) = int(in(k, 22));
        for (int s = 0; s < L.bondCap; ++s) {
          const int b = L.bond(s);
          bs.partner(k, s) = int(in(k, b));
          bs.intact(k, s) = (unsigned char)in(k, b + 1);
          bs.restLength(k, s) = in(k, b + 2);
          for (int d = 0; d < 3; ++d) {
            bs.shear(k, s, d) = in(k, b + 3 + d);
            bs.bending(k, s, d) = in(k, b + 6 + d);
          }
          bs.twist(k, s) = in(k, b + 9);
        }
        cs.count(k) = int(in(k, L.contactCount()));
        for (int s = 0; s < L.contactCap; ++s) {
          const int c = L.contact(s);
          cs.partnerId(k, s) = int(in(k, c));
          for (int d = 0; d < 3; ++d)
            cs.history(k, s, d) = in(k, c + 1 + d);
        }
        for (int w = 0; w < L.wallSlots; ++w)
          for (int d = 0; d < 3; ++d)
            cs.wallHistory(k, w, d) = in(k, L.wall(w) + d);
      });
}

/// \brief Bond partners (held as ids) and contact partners of the owned particles turned into
/// local indices through `indexOfId` (kernel "icedem::halo_remap"). Returns how many intact
/// bonds (and, with `contactsMustBeHeld`, contact candidates) name a particle this rank does
/// not hold: 0 unless the ghost layer is too thin. Before a rebuild the old candidates only
/// lend their histories (by id), so there they may be gone.
inline long long remapPartners(const ParticleState &ps, const BondState &bs, const ContactState &cs,
                               const IntView &indexOfId, bool contactsMustBeHeld) {
  const int bcap = bs.capacity, ccap = cs.capacity;
  long long missing = 0;
  Kokkos::parallel_reduce(
      "icedem::halo_remap", RangePolicy(0, ps.n),
      KOKKOS_LAMBDA(const int i, long long &lost) {
        for (int s = 0; s < bcap; ++s) {
          const int pid = bs.partner(i, s);
          if (pid < 0)
            continue;
          const int j = i < ps.nOwned ? indexOfId(pid) : -1;
          if (j < 0 && i < ps.nOwned && bs.intact(i, s))
            ++lost;
          // A broken bond whose partner is not held keeps its slot (the row's order is part of
          // the state) with a partner that no kernel reads: itself.
          bs.partner(i, s) = j < 0 ? i : j;
          if (i >= ps.nOwned)
            bs.partner(i, s) = -1;
        }
        const int count = cs.count(i) < ccap ? cs.count(i) : ccap;
        for (int s = 0; s < count; ++s) {
          const int j = indexOfId(cs.partnerId(i, s));
          if (j < 0 && contactsMustBeHeld)
            ++lost;
          cs.partner(i, s) = j < 0 ? i : j;
        }
      },
      missing);
  return missing;
}

/// \brief indexOfId(id(i)) = i for every particle held (kernel "icedem::halo_index").
inline void indexParticles(const ParticleState &ps, const IntView &indexOfId) {
  Kokkos::deep_copy(indexOfId, -1);
  Kokkos::parallel_for(
      "icedem::halo_index", RangePolicy(0, ps.n), KOKKOS_LAMBDA(const int i) { indexOfId(ps.id(i)) = i; });
}

/// \brief Position, velocity and spin of particles `from(k)` into buf(k, 0..8) (kernel
/// "icedem::halo_pack_ghosts").
inline void packGhostState(const ParticleState &ps, const IntView &from, const RecordView &buf) {
  Kokkos::parallel_for(
      "icedem::halo_pack_ghosts", RangePolicy(0, int(from.extent(0))), KOKKOS_LAMBDA(const int k) {
        const int i = from(k);
        for (int d = 0; d < 3; ++d) {
          buf(k, d) = ps.x(i, d);
          buf(k, 3 + d) = ps.v(i, d);
          buf(k, 6 + d) = ps.w(i, d);
        }
      });
}

/// \brief buf(k, 0..8) into ghost first + k (kernel "icedem::halo_unpack_ghosts").
inline void unpackGhostState(const RecordView &buf, int count, int first, const ParticleState &ps) {
  Kokkos::parallel_for(
      "icedem::halo_unpack_ghosts", RangePolicy(0, count), KOKKOS_LAMBDA(const int k) {
        const int i = first + k;
        for (int d = 0; d < 3; ++d) {
          ps.x(i, d) = buf(k, d);
          ps.v(i, d) = buf(k, 3 + d);
          ps.w(i, d) = buf(k, 6 + d);
        }
      });
}

} // namespace icedem
