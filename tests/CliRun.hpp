#pragma once
// Running the icedem binary from tests: where the binary and the cases are (overridable from the
// environment when a build is carried to another machine), and reading numbers off summary.json.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace icedem::test {

inline std::string envOr(const char *name, const char *fallback) {
  const char *v = std::getenv(name);
  return v && *v ? v : fallback;
}

/// The binary under test: ICEDEM_BINARY from the environment, else the one built with the suite.
inline std::string icedemBinary() { return envOr("ICEDEM_BINARY", ICEDEM_BINARY); }
/// The project's source tree (its cases): ICEDEM_SOURCE_DIR from the environment, else the build's.
inline std::string sourceDir() { return envOr("ICEDEM_SOURCE_DIR", ICEDEM_SOURCE_DIR); }

/// Runs `icedem run ARGS -q -o OUT` (output discarded); true on exit status 0.
inline bool runQuiet(const std::string &args, const std::filesystem::path &out) {
  const std::string cmd = icedemBinary() + " run " + args + " -q -o " + out.string() + " > /dev/null 2>&1";
  const int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) && WEXITSTATUS(raw) == 0;
}

inline std::string readFile(const std::filesystem::path &p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The rows of a CSV file, each split at the commas outside double quotes (quotes dropped).
inline std::vector<std::vector<std::string>> readCsv(const std::filesystem::path &p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cur;
    bool quoted = false;
    for (const char ch : line) {
      if (ch == '"')
        quoted = !quoted;
      else if (ch == ',' && !quoted) {
        cells.push_back(cur);
        cur.clear();
      } else
        cur += ch;
    }
    cells.push_back(cur);
    rows.push_back(cells);
  }
  return rows;
}

/// The number stored under `key` in a summary.json text (a test failure if absent).
inline double jsonNumber(const std::string &json, const std::string &key) {
  const std::regex re("\"" + key + "\": ([-+0-9.eE]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re))
    ADD_FAILURE() << "no " << key << " in summary";
  return m.empty() ? NAN : std::stod(m[1]);
}

} // namespace icedem::test
