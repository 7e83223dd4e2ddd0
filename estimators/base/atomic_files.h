#pragma once
// Output files are written whole or not at all: to a temporary file in the same
// folder, then renamed over the target (rename is atomic on POSIX file systems),
// so a reader or an interruption never sees a truncated summary.csv.

#include <filesystem>
#include <string>

namespace mpcal {

// Creates `dir` (and parents) if needed. Throws std::runtime_error naming it.
void EnsureDirectory(const std::filesystem::path& dir);

// Writes `content` to `path` atomically. Throws std::runtime_error naming the path.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& content);

}  // namespace mpcal
