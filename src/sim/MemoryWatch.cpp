#include "MemoryWatch.hpp"
#include "../../kernels/Types.hpp"

#include <impl/Kokkos_Profiling.hpp>

#include <cstring>
#include <mutex>
#include <stdexcept>

namespace icedem {
namespace {

namespace tools = Kokkos::Tools::Experimental;

// Allocations are made by host code (never inside a kernel); a lock keeps the counts exact if
// host threads allocate at once.
std::mutex gLock;
long long gInUse = 0, gPeak = 0;
bool gOn = false;
Kokkos::Tools::allocateDataFunction gPreviousAllocate = nullptr;
Kokkos::Tools::deallocateDataFunction gPreviousDeallocate = nullptr;

bool inEngineSpace(const Kokkos::Profiling::SpaceHandle &handle) {
  return std::strncmp(handle.name, MemSpace::name(), sizeof handle.name) == 0;
}

void onAllocate(const Kokkos::Profiling::SpaceHandle handle, const char *label, const void *ptr, const uint64_t size) {
  if (inEngineSpace(handle)) {
    const std::lock_guard<std::mutex> hold(gLock);
    gInUse += (long long)size;
    if (gInUse > gPeak)
      gPeak = gInUse;
  }
  if (gPreviousAllocate)
    gPreviousAllocate(handle, label, ptr, size);
}

void onDeallocate(const Kokkos::Profiling::SpaceHandle handle, const char *label, const void *ptr,
                  const uint64_t size) {
  if (inEngineSpace(handle)) {
    const std::lock_guard<std::mutex> hold(gLock);
    gInUse -= (long long)size;
  }
  if (gPreviousDeallocate)
    gPreviousDeallocate(handle, label, ptr, size);
}

} // namespace

MemoryWatch::MemoryWatch() {
  {
    const std::lock_guard<std::mutex> hold(gLock);
    if (gOn)
      throw std::logic_error("MemoryWatch: one watch at a time");
    gOn = true;
    gInUse = 0;
    gPeak = 0;
  }
  const tools::EventSet previous = tools::get_callbacks();
  gPreviousAllocate = previous.allocate_data;
  gPreviousDeallocate = previous.deallocate_data;
  tools::set_allocate_data_callback(onAllocate);
  tools::set_deallocate_data_callback(onDeallocate);
}

MemoryWatch::~MemoryWatch() {
  tools::set_allocate_data_callback(gPreviousAllocate);
  tools::set_deallocate_data_callback(gPreviousDeallocate);
  const std::lock_guard<std::mutex> hold(gLock);
  gOn = false;
}

long long MemoryWatch::inUse() const {
  const std::lock_guard<std::mutex> hold(gLock);
  return gInUse;
}
long long MemoryWatch::peak() const {
  const std::lock_guard<std::mutex> hold(gLock);
  return gPeak;
}

} // namespace icedem
