#pragma once
/// \brief Particle snapshots for ParaView: snapshots.h5 (one group per snapshot: position,
/// velocity, radius, intact_bonds, fragment) and an XDMF file beside it describing them as a
/// temporal collection of particle clouds (Polyvertex). Host-only (no Kokkos).
#include <string>
#include <vector>

namespace icedem {

struct SnapshotData {
  double time = 0.0;
  std::vector<double> position, velocity; ///< 3 per particle
  std::vector<double> radius, intactBonds, fragment;
};

class SnapshotsFile {
public:
  SnapshotsFile(const std::string &h5Path, const std::string &xdmfPath);
  /// Continues an existing file (a restart): keeps the snapshots at times <= `upTo`, drops later
  /// ones (written after the checkpoint), and appends from there. Creates the file if absent.
  SnapshotsFile(const std::string &h5Path, const std::string &xdmfPath, double upTo);
  ~SnapshotsFile();
  SnapshotsFile(const SnapshotsFile &) = delete;
  SnapshotsFile &operator=(const SnapshotsFile &) = delete;
  /// Writes one snapshot and rewrites the XDMF index (so an interrupted run keeps a valid one).
  void write(const SnapshotData &s);
  int count() const { return int(times_.size()); }

private:
  void writeIndex() const;
  long long file_ = -1;
  std::string h5Name_, xdmfPath_;
  std::vector<double> times_;
  std::vector<size_t> sizes_;
};

} // namespace icedem
