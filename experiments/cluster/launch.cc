// SPDX-License-Identifier: BSD-3-Clause
#include <charconv>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>

#include "estimators/base/config_error.h"
#include "experiments/cluster/cluster.h"

namespace mpcal::experiments {
namespace {

// The whole of `text` as a number of at least `least`, if it is one.
template <typename Int>
std::optional<Int> Whole(std::string_view text, Int least) {
  Int value{};
  const auto [end, error] =
      std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < least)
    return std::nullopt;
  return value;
}

[[noreturn]] void RefuseHook(const char* name, std::string_view value,
                             std::string_view form) {
  throw ConfigError(std::string(name) + "='" + std::string(value) +
                    "': this test hook takes " + std::string(form));
}

}  // namespace

TestFaults TestFaultsFromEnvironment() {
  TestFaults faults;
  constexpr const char* kFailBlock = "MPCAL_TEST_FAIL_BLOCK";
  if (const char* value = std::getenv(kFailBlock)) {
    const std::string_view text = value;
    const std::size_t colon = text.find(':');
    const auto rank = Whole<int>(text.substr(0, colon), 1);
    const auto block = colon == std::string_view::npos
                           ? std::nullopt
                           : Whole<std::int64_t>(text.substr(colon + 1), 0);
    if (!rank || !block)
      RefuseHook(kFailBlock, text, "RANK:BLOCK (a rank of 1 or more, a block index)");
    faults.fail_rank = *rank;
    faults.fail_from_block = *block;
  }
  constexpr const char* kExitBeforeJoin = "MPCAL_TEST_EXIT_BEFORE_JOIN";
  if (const char* value = std::getenv(kExitBeforeJoin)) {
    const auto rank = Whole<int>(value, 1);
    if (!rank) RefuseHook(kExitBeforeJoin, value, "RANK (a rank of 1 or more)");
    faults.exit_rank = *rank;
  }
  return faults;
}

int LaunchedRanks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    const char* value = std::getenv(name);
    if (value == nullptr) continue;
    char* end = nullptr;
    const long n = std::strtol(value, &end, 10);
    if (end != value && *end == '\0' && n >= 1 && n <= (1 << 24))
      return static_cast<int>(n);
  }
  return 1;
}

}  // namespace mpcal::experiments
