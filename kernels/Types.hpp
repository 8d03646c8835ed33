#pragma once
/// \brief Execution/memory space aliases and a small 3-vector for device code.
#include <Kokkos_Core.hpp>

#include <type_traits>
#include <math.h>
#include <cstdint>
#include <cstring>
#include <string>

namespace icedem {

using ExecSpace = Kokkos::DefaultExecutionSpace;
using MemSpace = ExecSpace::memory_space;
/// \brief Whether the engine's memory is a device's that the host cannot read (a GPU's).
constexpr bool kDeviceMemory = !Kokkos::SpaceAccessibility<Kokkos::HostSpace, MemSpace>::accessible;
/// \brief Every kernel is launched as light weight: on CUDA its functor (at most a few kB) goes to
/// the device as the kernel's argument. Kokkos' default puts a functor of more than 512 bytes in
/// constant memory, and before each such launch the host waits until the previous one has
/// finished with that buffer: most of the step's kernels (their Views and laws pass 512 bytes)
/// would then each wait for the one before. The launch changes no arithmetic.
using LightWeight = Kokkos::Experimental::WorkItemProperty::HintLightWeight_t;
using RangePolicy = Kokkos::RangePolicy<ExecSpace, LightWeight>;

/// \brief The stored type of the incremental bond and contact state: the bonds' shear force,
/// bending and twisting moments and the tangential contact histories. FP64 by default; FP32 with
/// the build option ICEDEM_STATE_FP32 (-DICEDEM_STATE_FP32=ON), which saves 28 bytes a bond slot
/// and 12 a contact slot and a wall. Every evaluation loads the stored value into
/// FP64, computes in FP64 and rounds the new state once when it is stored, the same way in every
/// kernel, so the runs stay deterministic and the kernels' items still agree bit for bit.
#if defined(ICEDEM_STATE_FP32)
using StateReal = float;
#else
using StateReal = double;
#endif
/// \brief "fp32" or "fp64": the incremental state's stored precision, for the bench and the summary.
constexpr const char *kStatePrecision = sizeof(StateReal) == 4 ? "fp32" : "fp64";

/// \brief How the bond and contact kernels spread their work over threads. Every choice gives the
/// same result bit for bit (each bond's evaluations take the same operands in the same order, and
/// each particle sums its forces in slot order); only the speed differs.
enum class KernelItems {
  Auto,     ///< the engine's choice by backend and size (kernelItemsFor); never passed to a kernel
  Particle, ///< bond kernel: one item per particle, which walks its row, each bond evaluated once
  Slot,     ///< bond kernel: one item per bond slot, each bond evaluated once
  Fused,    ///< one kernel of bonds and contacts, one item per particle, each bond from both ends
};

/// \brief The kernels' items under KernelItems::Auto on this backend. A GPU (LayoutLeft rows)
/// takes the fused kernel: each bond evaluated from both ends costs it less than the force rows'
/// traffic and one launch (an H200, FP64: 1.08-1.17x the throughput of bond slot items at 1e4
/// particles, 1.24-1.27x at 1e5, 1.12x at 1e6 and 4e6 against one item per particle, 22% less state).
/// A CPU, where the bond arithmetic dominates, takes one item per particle, each bond once (the
/// fused kernel ran at 0.65-0.75x there).
inline KernelItems kernelItemsFor() {
  constexpr bool gpuRows = std::is_same_v<Kokkos::View<int **, MemSpace>::array_layout, Kokkos::LayoutLeft>;
  return gpuRows ? KernelItems::Fused : KernelItems::Particle;
}

/// \brief The items an engine takes when asked for `items` (Auto: this backend's choice).
inline KernelItems resolveKernelItems(KernelItems items) {
  return items == KernelItems::Auto ? kernelItemsFor() : items;
}

/// \brief The names of the items in the enum's order, as run.kernel_items and `icedem bench
/// --items` spell them.
constexpr const char *kKernelItemsNames[] = {"auto", "particle", "slot", "fused"};

/// \brief The items of a name (the case file and the command line check it; another is Auto).
inline KernelItems kernelItemsNamed(const std::string &name) {
  for (int k = 0; k < 4; ++k)
    if (name == kKernelItemsNames[k])
      return KernelItems(k);
  return KernelItems::Auto;
}

/// \brief The name of the items (the summary names the resolved ones).
inline const char *kernelItemsName(KernelItems items) { return kKernelItemsNames[int(items)]; }

/// \brief How the closing kernel (walls, water, second half kick) gathers its sums: the wall
/// forces in fixed point and the largest displacement. Every form gives the same integers, so the
/// same result bit for bit; only the speed differs.
enum class ClosingItems {
  Auto,   ///< the engine's choice (closingItemsFor); never passed to a kernel
  Reduce, ///< one pass: the per-particle work inside a parallel_reduce
  /// The one pass as a team reduction, its sums a value of fixed size where the walls are 1 or 4
  /// (3 sums a wall + 1; teams of 64 threads on a GPU, joined by warp shuffles, one particle a
  /// thread up to 1024 teams); other wall counts as Reduce
  ReduceTeams,
  /// Two kernels: the wall forces on the particles within reach of a wall alone (a list built with
  /// the contact list), then water and kick over all particles without the wall code
  WallList,
};

/// \brief The closing kernel's passes under ClosingItems::Auto: the wall list on every backend,
/// size and wall count. Against the engine's earlier choice (on a GPU the team reduction for one
/// wall below 3e5 particles, the one reduction otherwise): on an H100 (FP64) 1.02x the step at 1e4
/// particles, 1.01-1.02x at 1e5, 1.05x at 1e6 and 4e6, 1.10x on a four-leg jacket (69 647
/// particles) and 1.04x over the HSVA 0.38 m/s case's 7 s; on 2 CPU threads 1.02-1.04x on the HSVA
/// sheet from 1e4 to 3e5 particles and 1.16-1.19x on the jacket.
inline ClosingItems closingItemsFor() { return ClosingItems::WallList; }

inline ClosingItems resolveClosingItems(ClosingItems items) {
  return items == ClosingItems::Auto ? closingItemsFor() : items;
}

/// \brief The names of the passes in the enum's order, as run.closing_kernel and `icedem bench
/// --closing` spell them.
constexpr const char *kClosingItemsNames[] = {"auto", "reduce", "reduce_teams", "wall_list"};

/// \brief The passes of a name (the case file and the command line check it; another is Auto).
inline ClosingItems closingItemsNamed(const std::string &name) {
  for (int k = 0; k < 4; ++k)
    if (name == kClosingItemsNames[k])
      return ClosingItems(k);
  return ClosingItems::Auto;
}

/// \brief The name of the passes (the summary names the resolved ones).
inline const char *closingItemsName(ClosingItems items) { return kClosingItemsNames[int(items)]; }

/// \brief Whether the next step's bonds and contacts are launched ahead (SimParams::forcesAhead),
/// by the name run.forces_ahead and `icedem bench --ahead` give: "on", "off", or "auto", the
/// engine's choice, on a GPU and not on a host backend (measured; docs/performance.md).
inline bool forcesAheadNamed(const std::string &name) { return name == "on" || (name == "auto" && kDeviceMemory); }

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
/// \brief a * b and a + b, each rounded on its own: never fused with another operation into one
/// rounding. nvcc fuses a*b+c into one fma by default (-fmad=true), and where it does depends on the
/// code around it, so the same function inlined into two kernels may round differently in each;
/// arithmetic that two kernels must do to the same bits (closeParticle) is written with these. On
/// the host they are the plain operations, as the host builds round them (x86-64 has no fma below
/// -march=native, and ICEDEM_NATIVE compiles with -ffp-contract=off).
KOKKOS_FORCEINLINE_FUNCTION double mulRn(double a, double b) {
#ifdef __CUDA_ARCH__
  return __dmul_rn(a, b);
#else
  return a * b;
#endif
}
KOKKOS_FORCEINLINE_FUNCTION double addRn(double a, double b) {
#ifdef __CUDA_ARCH__
  return __dadd_rn(a, b);
#else
  return a + b;
#endif
}
KOKKOS_FORCEINLINE_FUNCTION Vec3 mulRn(double s, const Vec3 &a) {
  return {mulRn(s, a.x), mulRn(s, a.y), mulRn(s, a.z)};
}
KOKKOS_FORCEINLINE_FUNCTION Vec3 addRn(const Vec3 &a, const Vec3 &b) {
  return {addRn(a.x, b.x), addRn(a.y, b.y), addRn(a.z, b.z)};
}
KOKKOS_FORCEINLINE_FUNCTION double dotRn(const Vec3 &a, const Vec3 &b) {
  return mulRn(a.x, b.x) + mulRn(a.y, b.y) + mulRn(a.z, b.z);
}
/// \brief The bits of a double as an integer (for a non-negative double their order is the double's).
KOKKOS_INLINE_FUNCTION long long doubleBits(double v) {
  long long b;
  memcpy(&b, &v, sizeof b);
  return b;
}
KOKKOS_INLINE_FUNCTION double bitsDouble(long long b) {
  double v;
  memcpy(&v, &b, sizeof v);
  return v;
}
/// \brief Whether every component of a is +0.0 (the bits of Vec3{}).
KOKKOS_INLINE_FUNCTION bool positiveZero(const Vec3 &a) {
  return (doubleBits(a.x) | doubleBits(a.y) | doubleBits(a.z)) == 0;
}

/// \brief Math wrappers that compile on host and device with any Kokkos version.
KOKKOS_INLINE_FUNCTION double sqrtd(double x) { return ::sqrt(x); }
KOKKOS_INLINE_FUNCTION double fabsd(double x) { return ::fabs(x); }
KOKKOS_INLINE_FUNCTION double norm(const Vec3 &a) { return sqrtd(dot(a, a)); }

/// \brief Read/write a row of a `View<double*[3]>`-like view as a Vec3.
template <class V> KOKKOS_FORCEINLINE_FUNCTION Vec3 load3(const V &v, int i) { return {v(i, 0), v(i, 1), v(i, 2)}; }
template <class V> KOKKOS_FORCEINLINE_FUNCTION void store3(const V &v, int i, const Vec3 &a) {
  using T = typename V::non_const_value_type;
  v(i, 0) = T(a.x);
  v(i, 1) = T(a.y);
  v(i, 2) = T(a.z);
}
template <class V> KOKKOS_INLINE_FUNCTION void add3(const V &v, int i, const Vec3 &a) {
  v(i, 0) += a.x;
  v(i, 1) += a.y;
  v(i, 2) += a.z;
}
/// \brief Same for rank-3 views `(i, slot, 3)`.
template <class V> KOKKOS_FORCEINLINE_FUNCTION Vec3 load3(const V &v, int i, int s) {
  return {double(v(i, s, 0)), double(v(i, s, 1)), double(v(i, s, 2))};
}
template <class V> KOKKOS_FORCEINLINE_FUNCTION void store3(const V &v, int i, int s, const Vec3 &a) {
  using T = typename V::non_const_value_type;
  v(i, s, 0) = T(a.x);
  v(i, s, 1) = T(a.y);
  v(i, s, 2) = T(a.z);
}

/// \brief Carries an incremental tangential quantity `a` along with a pair: removes its
/// component along the new unit normal `n` (the normal has tilted), turns it about `n` by the
/// small angle `phi` (the pair's mean spin along n times dt), and keeps its length.
KOKKOS_FORCEINLINE_FUNCTION Vec3 followPair(const Vec3 &a, const Vec3 &n, double phi) {
  const double a2 = dot(a, a);
  const double an = dot(a, n);
  const Vec3 t = a - an * n;
  const double t2 = (a2 - an * an) * (1.0 + phi * phi); // |t + phi n x t|^2
  if (!(t2 > 0.0))
    return Vec3{};
  return sqrtd(a2 / t2) * (t + phi * cross(n, t));
}

} // namespace icedem
