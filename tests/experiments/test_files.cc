#include "tests/experiments/test_files.h"

#include <unistd.h>

#include <fstream>
#include <sstream>

namespace mpcal::experiments::testing {

std::string Concat(std::initializer_list<std::string_view> parts) {
  std::string text;
  for (const std::string_view part : parts) text.append(part);
  return text;
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream s(text);
  for (std::string line; std::getline(s, line);) lines.push_back(line);
  return lines;
}

std::filesystem::path FreshTempDir(std::string_view name) {
  std::ostringstream leaf;
  leaf << "mpcal_" << name << '_' << ::getpid();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / leaf.str();
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace mpcal::experiments::testing
