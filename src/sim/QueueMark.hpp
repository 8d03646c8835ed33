#pragma once
/// \brief A mark in the device's queue of kernels: the host can wait until the work queued before
/// the mark has finished without waiting for the work queued after it. On CUDA an event recorded
/// on the engine's stream; on a host backend every kernel has finished when its launch returns,
/// so a mark holds nothing and waiting returns at once.
namespace icedem {

class QueueMark {
public:
  QueueMark();
  ~QueueMark();
  QueueMark(const QueueMark &) = delete;
  QueueMark &operator=(const QueueMark &) = delete;

  /// Marks the queue after the work launched so far.
  void record();
  /// Returns once the work before the last record() has finished (at once if none was recorded).
  void wait() const;

private:
  void *event_ = nullptr; ///< CUDA: the cudaEvent_t
};

} // namespace icedem
