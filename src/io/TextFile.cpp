#include "TextFile.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace icedem {

void writeTextAtomically(const std::string &path, const std::string &text) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::FILE *f = std::fopen(tmp.c_str(), "wb");
    if (!f)
      throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
    const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    const int err = written ? 0 : errno;
    if (std::fclose(f) != 0 || !written) {
      std::remove(tmp.c_str());
      throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(err ? err : errno));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot move " + tmp + " to " + path + ": " + ec.message());
  }
}

std::string readText(const std::string &path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

} // namespace icedem
