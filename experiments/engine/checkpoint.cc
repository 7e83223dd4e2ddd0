// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/engine/checkpoint.h"

#include <algorithm>

namespace mpcal::experiments {

std::optional<std::string> FingerprintMismatch(const RunFingerprint& expected,
                                               const RunFingerprint& found) {
  if (found.version != expected.version || found.revision != expected.revision) {
    return "it was made by mpcal " + found.version + " (" + found.revision +
           "), this is mpcal " + expected.version + " (" + expected.revision +
           "): a rebuilt binary may compute other bits";
  }
  for (const auto& [path, digest] : expected.inputs) {
    const auto same_path = [&p = path](const auto& input) { return input.first == p; };
    const auto it = std::find_if(found.inputs.begin(), found.inputs.end(), same_path);
    if (it == found.inputs.end()) return "it did not read the file '" + path + "'";
    if (it->second != digest) return "the file '" + path + "' has changed since";
  }
  if (found.inputs.size() != expected.inputs.size()) {
    return "it read files this study does not";
  }
  if (found.block_size != expected.block_size) {
    return "its block size is " + std::to_string(found.block_size) + ", not " +
           std::to_string(expected.block_size);
  }
  if (found.study_yaml != expected.study_yaml) {
    return "it was made by a different study file or --set values";
  }
  return std::nullopt;
}

}  // namespace mpcal::experiments
