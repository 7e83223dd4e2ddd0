#include "estimators/base/atomic_files.h"

#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <system_error>

namespace mpcal {

void EnsureDirectory(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    throw std::runtime_error("cannot create output folder '" + dir.string() +
                             "': " + ec.message());
  }
}

void WriteFileAtomically(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path temporary =
      path.string() + ".tmp." + std::to_string(static_cast<long>(::getpid()));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << content;
    out.flush();
    if (!out) {
      std::filesystem::remove(temporary);
      throw std::runtime_error("cannot write '" + temporary.string() + "'");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary);
    throw std::runtime_error("cannot rename '" + temporary.string() + "' to '" +
                             path.string() + "': " + ec.message());
  }
}

}  // namespace mpcal
