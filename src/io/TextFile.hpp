#pragma once
/// \brief Whole text files written so that a reader never sees half of one: the text goes to a
/// temporary file beside the target, which is then renamed over it (rename is atomic on POSIX).
/// Host-only (no Kokkos).
#include <string>

namespace icedem {

/// Writes `text` to `path` by write-then-rename; throws std::runtime_error naming the path when
/// the folder cannot be written or the disk is full.
void writeTextAtomically(const std::string &path, const std::string &text);

/// The whole file as text; throws std::runtime_error naming the path when it cannot be read.
std::string readText(const std::string &path);

} // namespace icedem
