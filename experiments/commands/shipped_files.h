// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The study files and tables mpcal ships, found by name. An installed binary,
// <prefix>/bin/mpcal, has them in <prefix>/share/mpcal/: configs/ (the studies) and
// data/ (the paper's tables). The build tree holds the same layout beside the
// binary's folder (links into the checkout, made by CMake), so a binary that was
// never installed finds the checkout's files; no path of the build or the source tree
// is compiled in.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace mpcal::experiments {

// The shipped files' folder: the binary's own folder joined with the install's path
// from bin/ to share/mpcal/. Empty when the binary's path is unknown; it may not
// exist (a binary copied elsewhere).
std::filesystem::path ShippedDir();

// What a command takes by name: a study (configs/NAME.yaml) or a table
// (data/NAME.csv).
enum class ShippedKind { kStudy, kTable };

// The file `argument` names: itself when it exists and is not a folder; else, when it
// is a bare name (no '/'), NAME, or NAME with the kind's extension added, in the
// kind's folder of `shipped`. nullopt when neither is a file.
std::optional<std::filesystem::path> FindGivenOrShipped(
    std::string_view argument, ShippedKind kind, const std::filesystem::path& shipped);

// For ->transform(): rewrites a shipped name to its file (FindGivenOrShipped in
// ShippedDir()); a file that exists stays as written. An argument that is neither is
// refused: "File does not exist: ARG", and for a bare name where to see the names.
CLI::Validator GivenOrShipped(ShippedKind kind);

// `mpcal --list-studies`: each kind's folder in `shipped` and the names in it.
std::string ListShipped(const std::filesystem::path& shipped);

}  // namespace mpcal::experiments
