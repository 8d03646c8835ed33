#include "QueueMark.hpp"

#include <Kokkos_Core.hpp>

#if defined(KOKKOS_ENABLE_CUDA)
#include <cuda_runtime.h>
#endif

#include <stdexcept>
#include <string>

namespace icedem {

#if defined(KOKKOS_ENABLE_CUDA)
namespace {
void check(cudaError_t status, const char *what) {
  if (status != cudaSuccess)
    throw std::runtime_error(std::string("QueueMark: ") + what + ": " + cudaGetErrorString(status));
}
} // namespace

QueueMark::QueueMark() {
  cudaEvent_t event;
  // No timing: the cheapest event to record and to wait for.
  check(cudaEventCreateWithFlags(&event, cudaEventDisableTiming), "cudaEventCreateWithFlags");
  event_ = event;
}

QueueMark::~QueueMark() {
  if (event_ != nullptr)
    cudaEventDestroy(static_cast<cudaEvent_t>(event_));
}

void QueueMark::record() {
  check(cudaEventRecord(static_cast<cudaEvent_t>(event_), Kokkos::Cuda().cuda_stream()), "cudaEventRecord");
}

void QueueMark::wait() const { check(cudaEventSynchronize(static_cast<cudaEvent_t>(event_)), "cudaEventSynchronize"); }
#else
QueueMark::QueueMark() = default;
QueueMark::~QueueMark() = default;
void QueueMark::record() {}
void QueueMark::wait() const {}
#endif

} // namespace icedem
