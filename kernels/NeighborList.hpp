#pragma once
/// \brief Verlet contact candidates from the cell list (kernel "icedem::contact_candidates"):
/// every pair closer than ri + rj + skin, full list, tangential history carried by partner id.
/// Each row is ordered by partner id, so that the contact forces of a particle are summed in an
/// order that depends neither on the cell grid nor on the particle order (sort-by-cell, or how
/// the sheet is split over MPI ranks).
#include "SortByCell.hpp"

namespace icedem {

/// \brief Calls f(j) for every particle j closer to particle i than ri + rj + skin (device code;
/// the cells in z, y, x order, each cell's particles in cell-list order).
template <class F>
KOKKOS_INLINE_FUNCTION void forEachCandidate(const ParticleState &ps, const CellList &cl, double skin, int i,
                                             const F &f) {
  const CellGrid &g = cl.grid;
  const double xi = ps.x(i, 0), yi = ps.x(i, 1), zi = ps.x(i, 2), ri = ps.radius(i);
  const int cx = g.coord(xi, g.ox, g.nx), cy = g.coord(yi, g.oy, g.ny), cz = g.coord(zi, g.oz, g.nz);
  for (int dz = -1; dz <= 1; ++dz) {
    const int z = cz + dz;
    if (z < 0 || z >= g.nz)
      continue;
    for (int dy = -1; dy <= 1; ++dy) {
      const int y = cy + dy;
      if (y < 0 || y >= g.ny)
        continue;
      for (int dx = -1; dx <= 1; ++dx) {
        const int xx = cx + dx;
        if (xx < 0 || xx >= g.nx)
          continue;
        const int cell = (z * g.ny + y) * g.nx + xx;
        for (int k = cl.cellStart(cell); k < cl.cellEnd(cell); ++k) {
          const int j = cl.order(k);
          if (j == i)
            continue;
          const double ddx = ps.x(j, 0) - xi, ddy = ps.x(j, 1) - yi, ddz = ps.x(j, 2) - zi;
          const double cut = ri + ps.radius(j) + skin;
          if (ddx * ddx + ddy * ddy + ddz * ddz < cut * cut)
            f(j);
        }
      }
    }
  }
}

/// \brief Sorts the first `stored` slots of particle i's row by partner id (insertion sort: a
/// dozen entries).
KOKKOS_INLINE_FUNCTION void sortRowById(const ContactState &c, int i, int stored) {
  for (int a = 1; a < stored; ++a) {
    const int pj = c.partner(i, a), pid = c.partnerId(i, a);
    const double g0 = c.history(i, a, 0), g1 = c.history(i, a, 1), g2 = c.history(i, a, 2);
    int b = a - 1;
    for (; b >= 0 && c.partnerId(i, b) > pid; --b) {
      c.partner(i, b + 1) = c.partner(i, b);
      c.partnerId(i, b + 1) = c.partnerId(i, b);
      for (int d = 0; d < 3; ++d)
        c.history(i, b + 1, d) = c.history(i, b, d);
    }
    c.partner(i, b + 1) = pj;
    c.partnerId(i, b + 1) = pid;
    c.history(i, b + 1, 0) = g0;
    c.history(i, b + 1, 1) = g1;
    c.history(i, b + 1, 2) = g2;
  }
}

/// \brief Empties slots [from, to) of particle i's row (the values of a fresh allocation).
KOKKOS_INLINE_FUNCTION void clearSlots(const ContactState &c, int i, int from, int to) {
  for (int s = from; s < to; ++s) {
    c.partner(i, s) = 0;
    c.partnerId(i, s) = -1;
    for (int d = 0; d < 3; ++d)
      c.history(i, s, d) = 0.0;
  }
}

/// \brief Writes particle i's candidates into its row (the first `cap` of them, each with the
/// tangential history that `history(jid, h)` finds for its id, zero if none) and returns how
/// many there are (device code).
template <class History>
KOKKOS_INLINE_FUNCTION int writeCandidates(const ParticleState &ps, const CellList &cl, double skin,
                                           const ContactState &c, int i, int cap, const History &history) {
  int count = 0;
  forEachCandidate(ps, cl, skin, i, [&](const int j) {
    if (count < cap) {
      const int jid = ps.id(j);
      c.partner(i, count) = j;
      c.partnerId(i, count) = jid;
      double h[3] = {0.0, 0.0, 0.0};
      history(jid, h);
      for (int d = 0; d < 3; ++d)
        c.history(i, count, d) = h[d];
    }
    ++count;
  });
  return count;
}

/// \brief Builds the candidate rows of `cs` (capacity as allocated) and returns the largest
/// number of candidates found for one particle (> capacity: the caller reallocates and calls
/// again). The rows of `prev` (the list before this build, same particle order) supply the
/// tangential history of pairs that stay candidates.
inline int buildContactCandidates(const ParticleState &ps, const CellList &cl, double skin, ContactState &cs,
                                  const ContactState &prev) {
  const int cap = cs.capacity;
  const int prevCap = prev.capacity;
  const ContactState c = cs;
  const ContactState p = prev;
  const ParticleState q = ps;
  const CellList cells = cl;
  int maxCount = 0;
  Kokkos::parallel_reduce(
      "icedem::contact_candidates", RangePolicy(0, ps.nOwned),
      KOKKOS_LAMBDA(const int i, int &localMax) {
        if (q.flags(i) == kFrozen) { // a finished batch case: no contacts to look for
          c.count(i) = 0;
          return;
        }
        const int prevCount = p.count(i) < prevCap ? p.count(i) : prevCap;
        const int count = writeCandidates(q, cells, skin, c, i, cap, [&](const int jid, double *h) {
          for (int s = 0; s < prevCount; ++s)
            if (p.partnerId(i, s) == jid) {
              for (int d = 0; d < 3; ++d)
                h[d] = p.history(i, s, d);
              return;
            }
        });
        c.count(i) = count;
        sortRowById(c, i, count < cap ? count : cap);
        if (count > localMax)
          localMax = count;
      },
      Kokkos::Max<int>(maxCount));
  return maxCount;
}

/// \brief Rows of at most this many slots are rebuilt in place (each item keeps its old row in
/// local memory meanwhile); longer ones are built beside the old list.
constexpr int kInPlaceContactSlots = 32;

/// \brief The same build as buildContactCandidates, with the rows of `cs` as the list before
/// this build, rebuilt in place: each item copies its particle's old row (partner ids and
/// history, at most kInPlaceContactSlots) before it writes the new one, which is then the one
/// buildContactCandidates writes into a fresh list, slot for slot, the unused slots emptied.
/// Returns the largest number of candidates found for one particle; a row that would hold more
/// than the capacity is put back as it was (its partner indices aside, which the next build
/// derives again), so that the caller can grow the rows and build from the old list.
inline int rebuildContactCandidatesInPlace(const ParticleState &ps, const CellList &cl, double skin, ContactState &cs) {
  const int cap = cs.capacity;
  if (cap > kInPlaceContactSlots)
    Kokkos::abort("rebuildContactCandidatesInPlace: rows longer than kInPlaceContactSlots");
  const ContactState c = cs;
  const ParticleState q = ps;
  const CellList cells = cl;
  int maxCount = 0;
  Kokkos::parallel_reduce(
      "icedem::contact_candidates", RangePolicy(0, ps.nOwned),
      KOKKOS_LAMBDA(const int i, int &localMax) {
        const int prevCount = c.count(i) < cap ? c.count(i) : cap;
        if (q.flags(i) == kFrozen) {
          clearSlots(c, i, 0, prevCount);
          c.count(i) = 0;
          return;
        }
        int oldId[kInPlaceContactSlots];
        double oldHistory[kInPlaceContactSlots][3];
        for (int s = 0; s < prevCount; ++s) {
          oldId[s] = c.partnerId(i, s);
          for (int d = 0; d < 3; ++d)
            oldHistory[s][d] = c.history(i, s, d);
        }
        const int count = writeCandidates(q, cells, skin, c, i, cap, [&](const int jid, double *h) {
          for (int s = 0; s < prevCount; ++s)
            if (oldId[s] == jid) {
              for (int d = 0; d < 3; ++d)
                h[d] = oldHistory[s][d];
              return;
            }
        });
        if (count > localMax)
          localMax = count;
        if (count > cap) { // the old row back: the caller builds longer rows from it
          for (int s = 0; s < prevCount; ++s) {
            c.partnerId(i, s) = oldId[s];
            for (int d = 0; d < 3; ++d)
              c.history(i, s, d) = oldHistory[s][d];
          }
          clearSlots(c, i, prevCount, cap);
          return;
        }
        c.count(i) = count;
        clearSlots(c, i, count, prevCount);
        sortRowById(c, i, count);
      },
      Kokkos::Max<int>(maxCount));
  return maxCount;
}

/// \brief Remembers the positions at this build (kernel "icedem::contact_reference").
inline void setReferencePositions(const ParticleState &ps) {
  auto x = ps.x;
  auto xRef = ps.xRef;
  Kokkos::parallel_for(
      "icedem::contact_reference", RangePolicy(0, ps.nOwned), KOKKOS_LAMBDA(const int i) {
        for (int d = 0; d < 3; ++d)
          xRef(i, d) = x(i, d);
      });
}

} // namespace icedem
