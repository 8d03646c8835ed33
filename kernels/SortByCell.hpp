#pragma once
/// \brief Cell binning (cell key, Kokkos::BinSort) and the permutation of the particle, bond and
/// contact state into cell order (kernels "icedem::cell_keys", "icedem::cell_offsets",
/// "icedem::sort_permute").
#include "State.hpp"
#include <Kokkos_Sort.hpp>

#include <cfloat>

namespace icedem {

/// \brief Uniform grid of cubic cells over a box.
struct CellGrid {
  double ox = 0, oy = 0, oz = 0, invSize = 1;
  int nx = 1, ny = 1, nz = 1;

  KOKKOS_INLINE_FUNCTION int coord(double v, double o, int nd) const {
    int c = int((v - o) * invSize);
    return c < 0 ? 0 : (c >= nd ? nd - 1 : c);
  }
  KOKKOS_INLINE_FUNCTION int cellOf(double x, double y, double z) const {
    return (coord(z, oz, nz) * ny + coord(y, oy, ny)) * nx + coord(x, ox, nx);
  }
  long long cells() const { return (long long)nx * ny * nz; }
};

/// \brief The smallest and largest coordinate along each axis of a set of particles, joined
/// as a sum (Kokkos::Sum): a join takes the smaller of the lows and the larger of the highs, exact.
struct Bounds {
  double lo[3], hi[3];
  KOKKOS_INLINE_FUNCTION Bounds &operator+=(const Bounds &o) {
    for (int d = 0; d < 3; ++d) {
      lo[d] = o.lo[d] < lo[d] ? o.lo[d] : lo[d];
      hi[d] = o.hi[d] > hi[d] ? o.hi[d] : hi[d];
    }
    return *this;
  }
  KOKKOS_INLINE_FUNCTION void operator+=(const volatile Bounds &o) volatile {
    for (int d = 0; d < 3; ++d) {
      lo[d] = o.lo[d] < lo[d] ? o.lo[d] : lo[d];
      hi[d] = o.hi[d] > hi[d] ? o.hi[d] : hi[d];
    }
  }
};

} // namespace icedem

namespace Kokkos {
/// The join's identity: no particle (+DBL_MAX lows, -DBL_MAX highs, as Kokkos::Min and Max start).
template <> struct reduction_identity<icedem::Bounds> {
  KOKKOS_FORCEINLINE_FUNCTION static icedem::Bounds sum() {
    return icedem::Bounds{{DBL_MAX, DBL_MAX, DBL_MAX}, {-DBL_MAX, -DBL_MAX, -DBL_MAX}};
  }
};
} // namespace Kokkos

namespace icedem {

/// \brief The smallest and largest coordinate of the particles along each axis, in one pass
/// (kernel "icedem::bounds"; +-DBL_MAX without particles).
struct ParticleBounds {
  Vec3View x;
  KOKKOS_INLINE_FUNCTION void operator()(const int i, Bounds &b) const {
    b += Bounds{{x(i, 0), x(i, 1), x(i, 2)}, {x(i, 0), x(i, 1), x(i, 2)}};
  }
};

inline void particleBounds(const ParticleState &ps, double (&lo)[3], double (&hi)[3]) {
  Bounds b;
  Kokkos::parallel_reduce("icedem::bounds", RangePolicy(0, ps.n), ParticleBounds{ps.x}, Kokkos::Sum<Bounds>(b));
  for (int d = 0; d < 3; ++d) {
    lo[d] = b.lo[d];
    hi[d] = b.hi[d];
  }
}

using KeyView = Kokkos::View<long long *, MemSpace>;

/// \brief Particles binned into cells: `order(k)` is the k-th particle in (cell, id) order and
/// particles of cell c are order(cellStart(c)) ... order(cellEnd(c) - 1).
struct CellList {
  CellGrid grid;
  KeyView keys;
  IntView cell, order, cellStart, cellEnd;
};

/// \brief Bins the particles: key = cell * n + index (unique, so the order is unique; ids may
/// exceed n on an MPI rank), BinSort by key with sorting inside bins, then the start and end of
/// every cell.
inline void buildCellList(const ParticleState &ps, const CellGrid &grid, CellList &cl) {
  const int n = ps.n;
  cl.grid = grid;
  if ((int)cl.keys.extent(0) != n) {
    cl.keys = KeyView("icedem::cellKey", n);
    cl.cell = IntView("icedem::cellOfParticle", n);
  }
  const long long ncell = grid.cells();
  if ((long long)cl.cellStart.extent(0) != ncell) {
    cl.cellStart = IntView("icedem::cellStart", ncell);
    cl.cellEnd = IntView("icedem::cellEnd", ncell);
  }
  auto x = ps.x;
  auto keys = cl.keys;
  auto cell = cl.cell;
  Kokkos::parallel_for(
      "icedem::cell_keys", RangePolicy(0, n), KOKKOS_LAMBDA(const int i) {
        const int c = grid.cellOf(x(i, 0), x(i, 1), x(i, 2));
        cell(i) = c;
        keys(i) = (long long)c * n + i;
      });
  using Op = Kokkos::BinOp1D<KeyView>;
  const long long maxKey = ncell * (long long)n;
  Kokkos::BinSort<KeyView, Op> sorter(keys, Op((int)ncell, 0LL, maxKey), true);
  sorter.create_permute_vector();
  if ((int)cl.order.extent(0) != n)
    cl.order = IntView("icedem::cellOrder", n);
  {
    const auto permutation = sorter.get_permute_vector();
    auto order = cl.order;
    Kokkos::parallel_for(
        "icedem::cell_order", RangePolicy(0, n), KOKKOS_LAMBDA(const int k) { order(k) = int(permutation(k)); });
  }
  Kokkos::deep_copy(cl.cellStart, 0);
  Kokkos::deep_copy(cl.cellEnd, 0);
  auto order = cl.order;
  auto cellStart = cl.cellStart;
  auto cellEnd = cl.cellEnd;
  Kokkos::parallel_for(
      "icedem::cell_offsets", RangePolicy(0, n), KOKKOS_LAMBDA(const int k) {
        const int c = cell(order(k));
        if (k == 0 || cell(order(k - 1)) != c)
          cellStart(c) = k;
        if (k == n - 1 || cell(order(k + 1)) != c)
          cellEnd(c) = k + 1;
      });
}

/// \brief The cell list of particles just put into the list's own order (permuteParticles with
/// cl.order): new particle k is old particle order(k), so it lies in that particle's cell, the
/// order is the identity and every cell keeps its range. The same keys, cells, order and ranges
/// as buildCellList over the permuted particles, without a second sort (kernels
/// "icedem::cell_keys", "icedem::cell_order").
inline void cellListInItsOrder(CellList &cl, int n) {
  auto keys = cl.keys;
  auto cell = cl.cell;
  auto order = cl.order;
  Kokkos::parallel_for(
      "icedem::cell_keys", RangePolicy(0, n), KOKKOS_LAMBDA(const int k) { keys(k) = cell(order(k)); });
  Kokkos::parallel_for(
      "icedem::cell_order", RangePolicy(0, n), KOKKOS_LAMBDA(const int k) {
        const long long c = keys(k);
        cell(k) = int(c);
        keys(k) = c * n + k;
        order(k) = k;
      });
}

/// \brief One field gathered into the order `order` (new index k holds old particle order(k)),
/// an index field mapped into the new order by `inverse`.
template <class Fd> struct PermuteField {
  typename Fd::view_type from, to;
  IntView order, inverse;

  KOKKOS_INLINE_FUNCTION void operator()(const int k) const {
    const int o = order(k);
    for (int s = 0; s < Fd::slotsOf(from); ++s)
      for (int c = 0; c < Fd::components; ++c) {
        const auto value = Fd::at(from, o, s, c);
        if constexpr (Fd::has(kIndex))
          Fd::at(to, k, s, c) = value < 0 ? -1 : inverse(value);
        else
          Fd::at(to, k, s, c) = value;
      }
  }
};

/// \brief One slot of a field through a scratch column: gathered into `column` in the new order
/// (an index mapped by `inverse`), then put back into the field in place.
template <class Fd> struct PermuteSlot {
  using Column = Kokkos::View<typename Fd::value_type **, MemSpace>;
  typename Fd::view_type field;
  Column column;
  IntView order, inverse;
  int slot;

  struct Gather {};
  struct Put {};
  KOKKOS_INLINE_FUNCTION void operator()(Gather, const int k) const {
    const int o = order(k);
    for (int c = 0; c < Fd::components; ++c) {
      const auto value = Fd::at(field, o, slot, c);
      if constexpr (Fd::has(kIndex))
        column(k, c) = value < 0 ? -1 : inverse(value);
      else
        column(k, c) = value;
    }
  }
  KOKKOS_INLINE_FUNCTION void operator()(Put, const int k) const {
    for (int c = 0; c < Fd::components; ++c)
      Fd::at(field, k, slot, c) = column(k, c);
  }
};

/// \brief Fields of slots larger than this many bytes are sorted one slot at a time (the contact
/// history of 12 slots from about 58 000 particles on). Two launches a slot cost nothing against
/// the steps between two sorts there; smaller fields, whose second copy costs little memory,
/// keep one launch each.
constexpr long long kSortBySlotAbove = 16LL << 20;

/// \brief Device memory that a sort gathers its fields through, kept from one sort to the next
/// (Simulation holds one), so that a sort of a small system allocates and frees nothing: each
/// field, or each slot of a field sorted by slot, of at most `limit` bytes is gathered into the
/// buffer and copied back in place, and the inverse permutation is kept too while it fits the
/// limit. Larger ones are allocated for the sort as without it (their sort's own traffic is
/// then the larger cost). The buffer grows to the largest such gather and stays.
struct SortScratch {
  long long limit = kSortBySlotAbove;
  Kokkos::View<double *, MemSpace> buffer; ///< 8-byte words
  IntView inverse;

  /// Whether a gather of `bytes` goes through the buffer (grown to hold it where needed).
  bool holds(long long bytes) {
    if (bytes > limit)
      return false;
    const size_t words = size_t((bytes + 7) / 8);
    if (buffer.extent(0) < words) {
      Kokkos::fence(); // the buffer may still be read by the last field's copy
      buffer = Kokkos::View<double *, MemSpace>();
      buffer = Kokkos::View<double *, MemSpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "icedem::sortScratch"),
                                                words);
    }
    return true;
  }
  template <class T> T *data() const { return reinterpret_cast<T *>(buffer.data()); }
  long long bytes() const { return (long long)(buffer.span() * sizeof(double) + inverse.span() * sizeof(int)); }
};

/// \brief Puts every field of `st` into the order `order`, one field at a time: a field with
/// the role kSorted is gathered into a new View that then replaces it; any other (scratch,
/// written before it is read) is freed and allocated again, zeroed. Only one field is ever
/// held twice, so the sort needs the state plus its largest field, not two copies of the state.
/// A field of slots larger than `bySlotAbove` bytes is sorted in place, one slot at a time
/// through a scratch column of one slot (two kernels a slot instead of one a field): the sort
/// then needs one slot beside the state, not a field. With `scratch` (SortScratch), a gather or a
/// column that fits its limit goes through its buffer instead and is copied back in place, and a
/// scratch field is filled again where it is: nothing is allocated.
template <class State>
void permuteState(State &st, int n, const IntView &order, const IntView &inverse, long long bySlotAbove,
                  SortScratch *scratch) {
  FieldTable<State>::visit([&](auto field) {
    using Fd = decltype(field);
    using View = typename Fd::view_type;
    View &member = Fd::of(st);
    const std::string label = member.label();
    const int slots = Fd::slotsOf(member);
    auto make = [&](const auto &alloc) {
      if constexpr (Fd::slots == Slots::None)
        return View(alloc, n);
      else
        return View(alloc, n, slots);
    };
    if constexpr (Fd::has(kSorted)) {
      const long long bytes = (long long)(member.span() * sizeof(typename Fd::value_type));
      if (Fd::slots != Slots::None && bytes > bySlotAbove) {
        using Slot = PermuteSlot<Fd>;
        using Value = typename Fd::value_type;
        const long long columnBytes = (long long)n * Fd::components * (long long)sizeof(Value);
        const typename Slot::Column column =
            scratch != nullptr && scratch->holds(columnBytes)
                ? typename Slot::Column(scratch->template data<Value>(), n, Fd::components)
                : typename Slot::Column(Kokkos::view_alloc(Kokkos::WithoutInitializing, "icedem::sortColumn"), n,
                                        Fd::components);
        for (int s = 0; s < slots; ++s) {
          const Slot k{member, column, order, inverse, s};
          Kokkos::parallel_for("icedem::sort_permute",
                               Kokkos::RangePolicy<ExecSpace, LightWeight, typename Slot::Gather>(0, n), k);
          Kokkos::parallel_for("icedem::sort_permute",
                               Kokkos::RangePolicy<ExecSpace, LightWeight, typename Slot::Put>(0, n), k);
        }
        return;
      }
      if (scratch != nullptr && scratch->holds(bytes)) {
        // Gathered into the buffer (a View over it, of the field's type and extents) and copied back.
        const View through = make(scratch->template data<typename Fd::value_type>());
        Kokkos::parallel_for("icedem::sort_permute", RangePolicy(0, n),
                             PermuteField<Fd>{member, through, order, inverse});
        Kokkos::deep_copy(ExecSpace(), member, through);
        return;
      }
      const View to = make(Kokkos::view_alloc(Kokkos::WithoutInitializing, label));
      Kokkos::parallel_for("icedem::sort_permute", RangePolicy(0, n), PermuteField<Fd>{member, to, order, inverse});
      member = to;
    } else {
      if (scratch != nullptr && int(member.extent(0)) == n) {
        Kokkos::deep_copy(ExecSpace(), member, field.empty); // filled again in place
        return;
      }
      member = View();
      member = make(label);
      if (field.empty != typename Fd::value_type(0))
        Kokkos::deep_copy(member, field.empty);
    }
  });
}

/// \brief Gathers every field with the role kSorted (State.hpp) into the order `order` (new
/// index k holds old particle order(k)), index fields mapped into the new order; the scratch
/// fields start again from zero (their empty value). Fields of slots larger than `bySlotAbove`
/// bytes go one slot at a time (permuteState). With `scratch`, gathers of up to its limit go
/// through its buffer and the fields stay where they are.
inline void permuteParticles(ParticleState &ps, BondState &bs, ContactState &cs, const IntView &order,
                             long long bySlotAbove = kSortBySlotAbove, SortScratch *scratch = nullptr) {
  const int n = ps.n;
  IntView inverse;
  if (scratch != nullptr && (long long)n * (long long)sizeof(int) <= scratch->limit) {
    if (int(scratch->inverse.extent(0)) != n)
      scratch->inverse = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "icedem::inversePermutation"), n);
    inverse = scratch->inverse;
  } else {
    inverse = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "icedem::inversePermutation"), n);
  }
  Kokkos::parallel_for(
      "icedem::sort_inverse", RangePolicy(0, n), KOKKOS_LAMBDA(const int k) { inverse(order(k)) = k; });
  permuteState(ps, n, order, inverse, bySlotAbove, scratch);
  permuteState(bs, n, order, inverse, bySlotAbove, scratch);
  permuteState(cs, n, order, inverse, bySlotAbove, scratch);
}

} // namespace icedem
