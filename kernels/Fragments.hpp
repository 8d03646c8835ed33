#pragma once
/// \brief Fragment labels: connected components of the intact-bond graph by label propagation
/// (kernel "icedem::fragments"): each particle takes the smallest id among itself and its bonded
/// partners until nothing changes. Run at snapshot times only.
#include "State.hpp"

namespace icedem {

/// \brief Fills `label` with the smallest particle id of each particle's fragment.
inline void labelFragments(const ParticleState &ps, const BondState &bs, const IntView &label) {
  const int cap = bs.capacity;
  auto id = ps.id;
  Kokkos::parallel_for(
      "icedem::fragments_init", RangePolicy(0, ps.n), KOKKOS_LAMBDA(const int i) { label(i) = id(i); });
  for (int sweep = 0; sweep < ps.n; ++sweep) {
    int changed = 0;
    Kokkos::parallel_reduce(
        "icedem::fragments", RangePolicy(0, ps.n),
        KOKKOS_LAMBDA(const int i, int &count) {
          int best = label(i);
          for (int s = 0; s < cap; ++s) {
            const int j = bs.partner(i, s);
            if (j < 0)
              break;
            if (bs.intact(i, s) && label(j) < best)
              best = label(j);
          }
          if (best < label(i)) {
            label(i) = best; // monotone: a racing reader sees the old or the new, both valid upper bounds
            ++count;
          }
        },
        changed);
    if (changed == 0)
      break;
  }
}

} // namespace icedem
