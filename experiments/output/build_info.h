// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// How this binary was made, for manifests.

#include <string_view>

namespace mpcal::experiments {

std::string_view Version();      // project version
std::string_view GitRevision();  // `git describe --always --dirty` at build time
std::string_view Compiler();     // compiler id and version
std::string_view BuildType();    // CMAKE_BUILD_TYPE

}  // namespace mpcal::experiments
