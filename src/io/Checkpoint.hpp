#pragma once
/// \brief Checkpoint files: named flat arrays (doubles, integers, bytes) and strings in one HDF5
/// file, each dataset under its path ("engine/x", "case0/structure_q", ...). Written to a
/// temporary file and renamed over the old one, so an interruption while writing never leaves a
/// broken checkpoint. Host-only (no Kokkos).
#include <map>
#include <string>
#include <vector>

namespace icedem {

struct CheckpointData {
  std::map<std::string, std::vector<double>> doubles;
  std::map<std::string, std::vector<long long>> ints;
  std::map<std::string, std::vector<unsigned char>> bytes;
  std::map<std::string, std::string> strings;

  /// Typed access that names the missing entry (throws std::runtime_error).
  const std::vector<double> &d(const std::string &name) const;
  const std::vector<long long> &i(const std::string &name) const;
  const std::vector<unsigned char> &b(const std::string &name) const;
  const std::string &s(const std::string &name) const;
  double scalar(const std::string &name) const { return d(name).at(0); }
  long long integer(const std::string &name) const { return i(name).at(0); }
};

void writeCheckpoint(const std::string &path, const CheckpointData &data);
CheckpointData readCheckpoint(const std::string &path);

} // namespace icedem
