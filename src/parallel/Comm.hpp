#pragma once
/// \brief The ranks of a run and the few collective operations the engine needs. Built with
/// MPI (-DICEDEM_ENABLE_MPI=ON) it wraps MPI_COMM_WORLD; without MPI it is the one-rank case,
/// where every operation is the identity. Every reduction combines the ranks' values in rank
/// order, so that all ranks hold bit-identical results (the structure's load, for one).
#include <string>
#include <vector>

namespace icedem {

class Comm {
public:
  /// The world of this process (one rank when MPI is not initialised).
  static const Comm &world();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }
  bool root() const { return rank_ == 0; }

  /// values[0, nSum) summed and values[nSum, nSum + nMax) maximised over the ranks, in place.
  void sumAndMax(double *values, int nSum, int nMax) const;
  void sumAndMax(long long *values, int nSum, int nMax) const;
  double sum(double v) const;
  long long sum(long long v) const;
  double max(double v) const;
  long long max(long long v) const;
  /// True on every rank when it is true on any.
  bool any(bool v) const { return max((long long)(v ? 1 : 0)) != 0; }

  /// Sends `send` to rank `to` while receiving from rank `from` (either -1: nothing); returns
  /// what was received.
  std::vector<double> exchange(const std::vector<double> &send, int to, int from) const;
  /// The same with sizes both sides know (the per-step ghost update): one message, no count.
  void exchange(const double *send, long long nSend, int to, double *recv, long long nRecv, int from) const;
  /// Concatenation of every rank's `part` in rank order, on every rank.
  std::vector<double> allGather(const std::vector<double> &part) const;
  /// Every rank's `part`, at rank 0 (the others get an empty list).
  std::vector<std::vector<double>> gather(const std::vector<double> &part) const;
  /// Rank 0's `v` on every rank.
  void broadcast(std::vector<double> &v) const;
  void barrier() const;

  /// \brief Collective error agreement: every rank passes its own status (0: none) and message.
  /// Returns on every rank the status of the lowest-numbered rank that failed (0 when none did)
  /// and sets `message` to that rank's message and `failedRank` to its rank. Every rank calls it
  /// at the same point, so no rank is left waiting for one that has given up.
  int agree(int status, std::string &message, int *failedRank = nullptr) const;

  /// \brief Ends every rank of the run now with `status` (MPI_Abort); the one-rank case exits the
  /// process. For an error found on one rank where the others may be inside a collective.
  [[noreturn]] void abort(int status) const;

private:
  int rank_ = 0, size_ = 1;
  friend class MpiSession;
};

/// \brief MPI for the life of the process (MPI_Init / MPI_Finalize); nothing without MPI.
class MpiSession {
public:
  MpiSession(int &argc, char **&argv);
  ~MpiSession();
  MpiSession(const MpiSession &) = delete;
  MpiSession &operator=(const MpiSession &) = delete;
  /// The rank of this process among those on its node (for picking its GPU).
  static int localRank();
  static bool enabled();
};

} // namespace icedem
