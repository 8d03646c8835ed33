#pragma once
/// \brief Bytes that Kokkos holds in the engine's memory space (MemSpace: the GPU's memory under
/// CUDA, the host's under OpenMP), counted from Kokkos' allocation events: now, and the most
/// since the watch began. A sort or a contact-list rebuild holds arrays twice for a moment; the
/// most is what decides how many particles fit on a card.
///
/// While a watch is on, Kokkos reports every allocation and deallocation to it (a callback per
/// event) and every kernel launch passes Kokkos' profiling hooks, so a watch belongs around what
/// it measures, not around timed steps. Only one watch can be on at a time; one that was set
/// before (a profiling tool's) is called as well.
namespace icedem {

class MemoryWatch {
public:
  MemoryWatch();  ///< starts from zero bytes
  ~MemoryWatch(); ///< puts back the callbacks that were set before
  MemoryWatch(const MemoryWatch &) = delete;
  MemoryWatch &operator=(const MemoryWatch &) = delete;

  /// Bytes allocated since the watch began less the bytes freed since (an array allocated
  /// before and freed since counts as less: the sum may be negative).
  long long inUse() const;
  long long peak() const; ///< the most of inUse() since the watch began
};

} // namespace icedem
