#pragma once
/// \brief Verlet contact candidates from the cell list (kernel "icedem::contact_candidates"):
/// every pair closer than ri + rj + skin, full list, tangential history carried by partner id.
/// Each row is ordered by partner id, so that the contact forces of a particle are summed in an
/// order that depends neither on the cell grid nor on the particle order (sort-by-cell, or how
/// the sheet is split over MPI ranks).
#include "SortByCell.hpp"

namespace icedem {

/// \brief Builds the candidate rows of `cs` (capacity as allocated) and returns the largest
/// number of candidates found for one particle (> capacity: the caller reallocates and calls
/// again). The rows of `prev` (the list before this build, same particle order) supply the
/// tangential history of pairs that stay candidates.
inline int buildContactCandidates(const ParticleState &ps, const CellList &cl, double skin, ContactState &cs,
                                  const ContactState &prev) {
  const int cap = cs.capacity;
  const int prevCap = prev.capacity;
  const CellGrid g = cl.grid;
  auto x = ps.x;
  auto radius = ps.radius;
  auto id = ps.id;
  auto flags = ps.flags;
  auto order = cl.order;
  auto cellStart = cl.cellStart;
  auto cellEnd = cl.cellEnd;
  const ContactState c = cs;
  const ContactState p = prev;
  int maxCount = 0;
  Kokkos::parallel_reduce(
      "icedem::contact_candidates", RangePolicy(0, ps.nOwned),
      KOKKOS_LAMBDA(const int i, int &localMax) {
        if (flags(i) == kFrozen) { // a finished batch case: no contacts to look for
          c.count(i) = 0;
          return;
        }
        const double xi = x(i, 0), yi = x(i, 1), zi = x(i, 2), ri = radius(i);
        const int cx = g.coord(xi, g.ox, g.nx), cy = g.coord(yi, g.oy, g.ny), cz = g.coord(zi, g.oz, g.nz);
        const int prevCount = p.count(i) < prevCap ? p.count(i) : prevCap;
        int count = 0;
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
              for (int k = cellStart(cell); k < cellEnd(cell); ++k) {
                const int j = order(k);
                if (j == i)
                  continue;
                const double ddx = x(j, 0) - xi, ddy = x(j, 1) - yi, ddz = x(j, 2) - zi;
                const double cut = ri + radius(j) + skin;
                if (ddx * ddx + ddy * ddy + ddz * ddz >= cut * cut)
                  continue;
                if (count < cap) {
                  const int jid = id(j);
                  c.partner(i, count) = j;
                  c.partnerId(i, count) = jid;
                  double h0 = 0.0, h1 = 0.0, h2 = 0.0;
                  for (int s = 0; s < prevCount; ++s) {
                    if (p.partnerId(i, s) == jid) {
                      h0 = p.history(i, s, 0);
                      h1 = p.history(i, s, 1);
                      h2 = p.history(i, s, 2);
                      break;
                    }
                  }
                  c.history(i, count, 0) = h0;
                  c.history(i, count, 1) = h1;
                  c.history(i, count, 2) = h2;
                }
                ++count;
              }
            }
          }
        }
        c.count(i) = count;
        // Insertion sort of the row by partner id (a dozen entries).
        const int stored = count < cap ? count : cap;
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
        if (count > localMax)
          localMax = count;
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
