#pragma once
/// \brief Execution/memory space aliases and a small 3-vector for device code.
#include <Kokkos_Core.hpp>

#include <type_traits>
#include <math.h>
#include <cstdint>

namespace icedem {

using ExecSpace = Kokkos::DefaultExecutionSpace;
using MemSpace = ExecSpace::memory_space;
using RangePolicy = Kokkos::RangePolicy<ExecSpace>;

/// \brief How the bond and contact kernels spread their work over threads. Every choice gives the
/// same result bit for bit (each bond's evaluations take the same operands in the same order, and
/// each particle sums its forces in slot order); only the speed differs.
enum class KernelItems {
  Auto,     ///< the engine's choice by backend and size (kernelItemsFor); never passed to a kernel
  Particle, ///< bond kernel: one item per particle, which walks its row, each bond evaluated once
  Slot,     ///< bond kernel: one item per bond slot, each bond evaluated once
  Fused,    ///< one kernel of bonds and contacts, one item per particle, each bond from both ends
};

/// \brief Below this many owned particles a GPU (LayoutLeft rows) takes KernelItems::Slot. On an
/// H200 the bond kernel took 9.7 us instead of 21.9 us at 1e4 particles with slot items, the
/// same at 1e5, and 1.26x and 1.31x as long at 1e6 and 4e6, where each slot reads its
/// particle's operands again from memory.
constexpr long long kSlotItemsBelow = 200000;

/// \brief The bond kernel's items under KernelItems::Auto for n owned particles on this backend.
inline KernelItems kernelItemsFor(long long n) {
  constexpr bool gpuRows = std::is_same_v<Kokkos::View<int **, MemSpace>::array_layout, Kokkos::LayoutLeft>;
  return gpuRows && n < kSlotItemsBelow ? KernelItems::Slot : KernelItems::Particle;
}

/// The end of the id range that holds every particle ([0, kAllIds) selects all of them).
constexpr int kAllIds = 2147483647;

/// \brief A plain 3-vector with the arithmetic that the force laws need.
struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
  Vec3() = default;
  KOKKOS_INLINE_FUNCTION Vec3(double a, double b, double c) : x(a), y(b), z(c) {}
  KOKKOS_INLINE_FUNCTION Vec3 &operator+=(const Vec3 &o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  KOKKOS_INLINE_FUNCTION Vec3 &operator-=(const Vec3 &o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
};

KOKKOS_INLINE_FUNCTION Vec3 operator+(const Vec3 &a, const Vec3 &b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
KOKKOS_INLINE_FUNCTION Vec3 operator-(const Vec3 &a, const Vec3 &b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
KOKKOS_INLINE_FUNCTION Vec3 operator-(const Vec3 &a) { return {-a.x, -a.y, -a.z}; }
KOKKOS_INLINE_FUNCTION Vec3 operator*(double s, const Vec3 &a) { return {s * a.x, s * a.y, s * a.z}; }
KOKKOS_INLINE_FUNCTION Vec3 operator*(const Vec3 &a, double s) { return {s * a.x, s * a.y, s * a.z}; }
KOKKOS_INLINE_FUNCTION double dot(const Vec3 &a, const Vec3 &b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
KOKKOS_INLINE_FUNCTION Vec3 cross(const Vec3 &a, const Vec3 &b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// \brief Math wrappers that compile on host and device with any Kokkos version.
KOKKOS_INLINE_FUNCTION double sqrtd(double x) { return ::sqrt(x); }
KOKKOS_INLINE_FUNCTION double fabsd(double x) { return ::fabs(x); }
KOKKOS_INLINE_FUNCTION double norm(const Vec3 &a) { return sqrtd(dot(a, a)); }

/// \brief Read/write a row of a `View<double*[3]>`-like view as a Vec3.
template <class V> KOKKOS_FORCEINLINE_FUNCTION Vec3 load3(const V &v, int i) { return {v(i, 0), v(i, 1), v(i, 2)}; }
template <class V> KOKKOS_FORCEINLINE_FUNCTION void store3(const V &v, int i, const Vec3 &a) {
  v(i, 0) = a.x;
  v(i, 1) = a.y;
  v(i, 2) = a.z;
}
template <class V> KOKKOS_INLINE_FUNCTION void add3(const V &v, int i, const Vec3 &a) {
  v(i, 0) += a.x;
  v(i, 1) += a.y;
  v(i, 2) += a.z;
}
/// \brief Same for rank-3 views `(i, slot, 3)`.
template <class V> KOKKOS_FORCEINLINE_FUNCTION Vec3 load3(const V &v, int i, int s) {
  return {v(i, s, 0), v(i, s, 1), v(i, s, 2)};
}
template <class V> KOKKOS_FORCEINLINE_FUNCTION void store3(const V &v, int i, int s, const Vec3 &a) {
  v(i, s, 0) = a.x;
  v(i, s, 1) = a.y;
  v(i, s, 2) = a.z;
}

/// \brief Carries an incremental tangential quantity `a` along with a pair: removes its
/// component along the new unit normal `n` (the normal has tilted), turns it about `n` by the
/// small angle `phi` (the pair's mean spin along n times dt), and keeps its length.
KOKKOS_INLINE_FUNCTION Vec3 followPair(const Vec3 &a, const Vec3 &n, double phi) {
  const double a2 = dot(a, a);
  const double an = dot(a, n);
  const Vec3 t = a - an * n;
  const double t2 = (a2 - an * an) * (1.0 + phi * phi); // |t + phi n x t|^2
  if (!(t2 > 0.0))
    return Vec3{};
  return sqrtd(a2 / t2) * (t + phi * cross(n, t));
}

} // namespace icedem
