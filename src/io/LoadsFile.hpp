#pragma once
/// \brief Load histories in HDF5: one chunked, extendible 1-D dataset of doubles per column under
/// /loads, each with a "units" attribute, appended in blocks. Host-only (no Kokkos).
#include <string>
#include <vector>

namespace icedem {

struct LoadColumn {
  std::string name, units;
};

class LoadsFile {
public:
  LoadsFile(const std::string &path, const std::vector<LoadColumn> &columns);
  ~LoadsFile();
  LoadsFile(const LoadsFile &) = delete;
  LoadsFile &operator=(const LoadsFile &) = delete;
  /// One row, a value per column.
  void append(const std::vector<double> &row);
  /// Writes the buffered rows out.
  void flush();

private:
  std::string path_;
  long long file_ = -1;
  std::vector<long long> datasets_;
  std::vector<std::vector<double>> buffer_;
  unsigned long long rows_ = 0;
};

/// \brief Reads one column of a loads.h5 file (throws std::runtime_error when absent).
std::vector<double> readLoadColumn(const std::string &path, const std::string &name);
/// \brief Turns off HDF5's own printing of its error stack: every HDF5 failure of icedem is
/// reported as an exception naming the file (call once, at the start of the process).
void quietHdf5Errors();

/// \brief Names of the columns of a loads.h5 file.
std::vector<std::string> loadColumnNames(const std::string &path);

} // namespace icedem
