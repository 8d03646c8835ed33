// The variants of a parameter sweep and the table of their results.
#include "Sweep.hpp"
#include "../config/CaseConfig.hpp"
#include "../io/TextFile.hpp"

#include <cctype>
#include <fstream>
#include <set>
#include <sstream>

namespace icedem {

namespace {

std::string trim(const std::string &s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos)
    return "";
  const size_t b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

/// A value as a name part: letters, digits, '.', '+' and '-' kept, every run of other
/// characters one '_' (none at the ends): [-0.1, 0, 0] is -0.1_0_0.
std::string namePart(const std::string &value) {
  std::string out;
  bool gap = false;
  for (const char ch : value) {
    if (std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '+' || ch == '-') {
      if (gap && !out.empty())
        out += '_';
      out += ch;
      gap = false;
    } else {
      gap = true;
    }
  }
  return out.empty() ? "x" : out;
}

/// A CSV field: quoted (quotes doubled) where it holds a comma, a quote or a line break.
std::string csvField(const std::string &s) {
  if (s.find_first_of(",\"\n") == std::string::npos)
    return s;
  std::string out = "\"";
  for (const char ch : s)
    out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

/// A JSON scalar's text as a table cell: a string without its quotes, null as empty.
std::string cell(const std::string &json) {
  if (json == "null")
    return "";
  if (json.size() >= 2 && json.front() == '"' && json.back() == '"')
    return json.substr(1, json.size() - 2);
  return json;
}

} // namespace

SweepAxis parseSweepAxis(const std::string &arg) {
  const size_t eq = arg.find('=');
  SweepAxis axis;
  axis.key = trim(arg.substr(0, eq));
  if (eq == std::string::npos || axis.key.empty())
    throw ConfigError("--vary " + arg + ": expected key=value1,value2,... (for example structure.upward_angle=45,55)");
  const std::string list = arg.substr(eq + 1);
  int depth = 0;
  bool quoted = false;
  std::string current;
  auto push = [&] {
    const std::string v = trim(current);
    if (v.empty())
      throw ConfigError("--vary " + arg + ": an empty value (two commas, or a comma at an end)");
    axis.values.push_back(v);
    current.clear();
  };
  for (const char ch : list) {
    if (ch == '"')
      quoted = !quoted;
    else if (!quoted && ch == '[')
      ++depth;
    else if (!quoted && ch == ']')
      --depth;
    if (ch == ',' && depth == 0 && !quoted) {
      push();
      continue;
    }
    current += ch;
  }
  if (quoted || depth != 0)
    throw ConfigError("--vary " + arg + ": an unclosed quote or bracket");
  push();
  return axis;
}

std::vector<SweepVariant> expandSweep(const std::vector<SweepAxis> &axes) {
  if (axes.empty())
    throw ConfigError("a sweep needs at least one --vary key=value1,value2,...");
  std::set<std::string> keys;
  size_t total = 1;
  for (const auto &a : axes) {
    if (!keys.insert(a.key).second)
      throw ConfigError("--vary " + a.key + ": the key is varied twice (give all its values in one --vary)");
    total *= a.values.size();
    if (total > size_t(kMaxSweepVariants))
      throw ConfigError("the sweep has more than " + std::to_string(kMaxSweepVariants) +
                        " variants (the product of the numbers of values); split it into several sweeps");
  }
  std::vector<SweepVariant> out(total);
  for (size_t k = 0; k < total; ++k) {
    size_t rest = k;
    std::vector<size_t> index(axes.size());
    for (size_t a = axes.size(); a-- > 0;) { // the last axis fastest
      index[a] = rest % axes[a].values.size();
      rest /= axes[a].values.size();
    }
    SweepVariant &v = out[k];
    std::ostringstream name;
    name << (k < 10 ? "0" : "") << k;
    for (size_t a = 0; a < axes.size(); ++a) {
      const std::string &value = axes[a].values[index[a]];
      v.sets.push_back(axes[a].key + "=" + value);
      v.values.push_back(value);
      const size_t dot = axes[a].key.rfind('.');
      name << "_" << (dot == std::string::npos ? axes[a].key : axes[a].key.substr(dot + 1)) << "-" << namePart(value);
    }
    v.name = name.str();
  }
  return out;
}

std::map<std::string, std::string> readSummaryScalars(const fs::path &file) {
  std::map<std::string, std::string> out;
  std::ifstream in(file);
  std::string line;
  // icedem's summaries put each top-level entry on a line of its own, indented by two spaces;
  // nested objects are indented further and their closing braces end with "}".
  while (std::getline(in, line)) {
    if (line.size() < 4 || line.compare(0, 3, "  \"") != 0)
      continue;
    const size_t keyEnd = line.find("\": ", 3);
    if (keyEnd == std::string::npos)
      continue;
    std::string value = line.substr(keyEnd + 3);
    if (!value.empty() && value.back() == ',')
      value.pop_back();
    if (value.empty() || value.front() == '{' || value.front() == '[')
      continue;
    out[line.substr(3, keyEnd - 3)] = value;
  }
  return out;
}

const std::vector<std::string> kSweepColumns = {"status",
                                                "simulated_time_s",
                                                "particles",
                                                "bonds_initial",
                                                "bonds_intact",
                                                "F0_N",
                                                "Fb_N",
                                                "Fc_N",
                                                "mean_N",
                                                "std_N",
                                                "frequency_Hz",
                                                "frequency_peaks_Hz",
                                                "breaking_peaks",
                                                "breaking_length_mean_m",
                                                "Fx_step_max_N",
                                                "F0_N_z",
                                                "Fb_N_z",
                                                "mean_N_z",
                                                "F0_N_support",
                                                "iso_croasdale_FH_N",
                                                "iso_croasdale_FV_N",
                                                "iso_ralston_FH_N",
                                                "iso_ralston_FV_N",
                                                "wall_time_s"};

int writeSweepTable(const fs::path &root, const std::vector<SweepAxis> &axes, const std::vector<SweepVariant> &variants,
                    const std::vector<std::string> &folders) {
  std::ostringstream csv;
  csv << "variant,folder";
  for (const auto &a : axes)
    csv << "," << csvField(a.key);
  for (const auto &c : kSweepColumns)
    csv << "," << c;
  csv << "\n";
  for (size_t k = 0; k < variants.size(); ++k) {
    const auto scalars = readSummaryScalars(root / folders[k] / "summary.json");
    csv << csvField(variants[k].name) << "," << csvField(folders[k]);
    for (const auto &v : variants[k].values) // a string value without its TOML quotes
      csv << "," << csvField(v.size() >= 2 && v.front() == '"' && v.back() == '"' ? v.substr(1, v.size() - 2) : v);
    for (const auto &c : kSweepColumns) {
      const auto it = scalars.find(c);
      csv << "," << (it == scalars.end() ? "" : csvField(cell(it->second)));
    }
    csv << "\n";
  }
  writeTextAtomically((root / "sweep.csv").string(), csv.str());
  return int(variants.size());
}

} // namespace icedem
