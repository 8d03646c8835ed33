#pragma once
/// \brief A minimal ordered JSON object writer for run summaries.
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace icedem {

class JsonObject {
public:
  JsonObject &add(const std::string &key, double v) { return raw(key, number(v)); }
  /// An array of numbers.
  JsonObject &add(const std::string &key, const std::vector<double> &v) {
    std::string out = "[";
    for (size_t k = 0; k < v.size(); ++k)
      out += (k ? ", " : "") + number(v[k]);
    return raw(key, out + "]");
  }
  JsonObject &add(const std::string &key, long long v) { return raw(key, std::to_string(v)); }
  JsonObject &add(const std::string &key, int v) { return raw(key, std::to_string(v)); }
  JsonObject &add(const std::string &key, bool v) { return raw(key, v ? "true" : "false"); }
  JsonObject &add(const std::string &key, const std::string &v) { return raw(key, quote(v)); }
  JsonObject &add(const std::string &key, const char *v) { return raw(key, quote(v)); }
  JsonObject &add(const std::string &key, const JsonObject &v) { return raw(key, v.str(2)); }
  /// An array of objects, each on one line.
  JsonObject &add(const std::string &key, const std::vector<JsonObject> &v) {
    std::string out = "[";
    for (size_t k = 0; k < v.size(); ++k)
      out += std::string(k ? "," : "") + "\n    " + v[k].line();
    return raw(key, out + (v.empty() ? "]" : "\n  ]"));
  }
  JsonObject &raw(const std::string &key, const std::string &json) {
    items_.emplace_back(key, json);
    return *this;
  }
  std::string str(int indent = 0) const {
    std::string pad(indent + 2, ' '), out = "{\n";
    for (size_t k = 0; k < items_.size(); ++k)
      out += pad + quote(items_[k].first) + ": " + items_[k].second + (k + 1 < items_.size() ? ",\n" : "\n");
    return out + std::string(indent, ' ') + "}";
  }
  /// The object on one line: {"key": value, ...}.
  std::string line() const {
    std::string out = "{";
    for (size_t k = 0; k < items_.size(); ++k)
      out += (k ? ", " : "") + quote(items_[k].first) + ": " + items_[k].second;
    return out + "}";
  }
  static std::string number(double v) {
    if (!std::isfinite(v))
      return "null";
    std::ostringstream s;
    s.precision(12);
    s << v;
    return s.str();
  }
  static std::string quote(const std::string &s) {
    std::string o = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') {
        o += '\\';
        o += c;
      } else if (c == '\n') {
        o += "\\n";
      } else if ((unsigned char)c < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", c);
        o += buf;
      } else {
        o += c;
      }
    }
    return o + "\"";
  }

private:
  std::vector<std::pair<std::string, std::string>> items_;
};

} // namespace icedem
