#pragma once
/// \brief A parameter sweep: the variants of one case (every combination of the varied values),
/// their folders, and the table of their load statistics.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace icedem {

namespace fs = std::filesystem;

/// \brief One varied key and its values, each a case-file value as `--set` takes it (a number, a
/// quoted string, an array).
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};

/// \brief One case of the sweep: its folder name, the `key=value` settings that make it, and the
/// value of each axis.
struct SweepVariant {
  std::string name;
  std::vector<std::string> sets;
  std::vector<std::string> values;
};

/// Parses `key=v1,v2,...`: the values are split at the commas outside brackets and quotes, so an
/// array value (`[-0.1, 0.0, 0.0]`) stays whole. ConfigError for a missing key, an empty value or
/// no values.
SweepAxis parseSweepAxis(const std::string &arg);

/// Every combination of the axes' values (the first axis slowest), named `NN_key-value...` in
/// sweep order (the last component of each key, the value with each run of characters other
/// than letters, digits, '.', '+' and '-' made one '_': [-0.1, 0, 0] is -0.1_0_0). ConfigError for a key varied twice,
/// or more than kMaxSweepVariants variants.
std::vector<SweepVariant> expandSweep(const std::vector<SweepAxis> &axes);

constexpr int kMaxSweepVariants = 64;

/// The top-level number, string and boolean entries of a summary.json as icedem writes it (one
/// entry a line), as their JSON text; nested objects and arrays are left out. An unreadable
/// file gives an empty map.
std::map<std::string, std::string> readSummaryScalars(const fs::path &file);

/// The columns of sweep.csv after the variant, its folder and the varied keys.
extern const std::vector<std::string> kSweepColumns;

/// Writes `root`/sweep.csv: one row per variant, its folder (relative to `root`), the axes'
/// values, then kSweepColumns from the variant's summary.json (empty where a summary or an entry
/// is missing: a variant not run, or interrupted before its summary). Returns the rows written.
int writeSweepTable(const fs::path &root, const std::vector<SweepAxis> &axes, const std::vector<SweepVariant> &variants,
                    const std::vector<std::string> &folders);

} // namespace icedem
