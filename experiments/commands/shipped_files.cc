// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/shipped_files.h"

#include <algorithm>
#include <sstream>
#include <system_error>
#include <vector>

namespace mpcal::experiments {
namespace {

struct KindFiles {
  std::string_view folder;
  std::string_view extension;
  std::string_view noun;
  std::string_view example;
};

KindFiles FilesOf(ShippedKind kind) {
  if (kind == ShippedKind::kStudy)
    return {"configs", ".yaml", "studies", "mpcal run table1 --out DIR"};
  return {"data", ".csv", "tables", "mpcal fit-table table1 --table paper_table1"};
}

bool IsBareName(std::string_view argument) {
  return !argument.empty() && argument.find('/') == std::string_view::npos &&
         argument != "." && argument != "..";
}

bool IsFileOrDevice(const std::filesystem::path& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  return std::filesystem::exists(status) && !std::filesystem::is_directory(status);
}

// The names of the kind's files in `folder`, sorted; empty when it is unreadable.
std::vector<std::string> NamesIn(const std::filesystem::path& folder,
                                 std::string_view extension) {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    const std::filesystem::path& path = entry.path();
    if (path.extension() == extension && IsFileOrDevice(path))
      names.push_back(path.stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

std::filesystem::path ShippedDir() {
  std::error_code error;
  const std::filesystem::path binary =
      std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return {};
  return (binary.parent_path() / MPCAL_SHIPPED_FROM_BINARY).lexically_normal();
}

std::optional<std::filesystem::path> FindGivenOrShipped(
    std::string_view argument, ShippedKind kind, const std::filesystem::path& shipped) {
  const std::filesystem::path given(argument);
  if (IsFileOrDevice(given)) return given;
  if (!IsBareName(argument) || shipped.empty()) return std::nullopt;
  const KindFiles files = FilesOf(kind);
  std::string name(argument);
  if (!name.ends_with(files.extension)) name += files.extension;
  const std::filesystem::path candidate = shipped / files.folder / name;
  if (IsFileOrDevice(candidate)) return candidate;
  return std::nullopt;
}

CLI::Validator GivenOrShipped(ShippedKind kind) {
  return CLI::Validator(
      [kind](std::string& text) {
        if (const auto found = FindGivenOrShipped(text, kind, ShippedDir())) {
          text = found->string();
          return std::string();
        }
        std::error_code error;
        if (std::filesystem::is_directory(text, error))
          return "File is actually a directory: " + text;
        std::string message = "File does not exist: " + text;
        if (IsBareName(text)) {
          message += ", nor is it the name of one of the shipped " +
                     std::string(FilesOf(kind).noun) +
                     " (mpcal --list-studies names them)";
        }
        return message;
      },
      "FILE or shipped name");
}

std::string ListShipped(const std::filesystem::path& shipped) {
  if (shipped.empty())
    return "Shipped studies and tables: not found (this binary cannot read its own "
           "path, /proc/self/exe)\n";
  std::ostringstream text;
  for (const ShippedKind kind : {ShippedKind::kStudy, ShippedKind::kTable}) {
    const KindFiles files = FilesOf(kind);
    const std::filesystem::path folder = shipped / files.folder;
    const std::vector<std::string> names = NamesIn(folder, files.extension);
    text << "Shipped " << files.noun << ", in " << folder.string();
    if (names.empty()) {
      text << ": none (the folder is missing or empty: this mpcal is neither installed "
              "nor built in a checkout)\n";
      continue;
    }
    text << " (a name stands for its file: " << files.example << "):\n";
    for (const std::string& name : names) text << "  " << name << '\n';
  }
  return text.str();
}

}  // namespace mpcal::experiments
