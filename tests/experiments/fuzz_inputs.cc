// SPDX-License-Identifier: BSD-3-Clause
#include "tests/experiments/fuzz_inputs.h"

#include <algorithm>

namespace mpcal::experiments::testing {

std::vector<std::filesystem::path> FuzzInputs(
    std::string_view target, std::initializer_list<std::string_view> kinds) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (const std::string_view kind : kinds) {
    const fs::path dir = fs::path(MPCAL_SOURCE_DIR) / "tests/fuzz" / kind / target;
    if (!fs::is_directory(dir)) {
      throw std::runtime_error("no fuzz inputs folder " + dir.string());
    }
    for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
      if (entry.is_regular_file() && entry.path().filename() != "README.md") {
        files.push_back(entry.path());
      }
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace mpcal::experiments::testing
