// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// checkpoint.json: the state of an unfinished study (engine/checkpoint.h), written
// atomically every few seconds and on interruption. Doubles are stored in JSON's
// round-trip form, so the resumed run merges the same bits an uninterrupted run
// would. The file carries its own SHA-256 (of the payload's text): a truncated,
// padded or hand-edited checkpoint is refused, never taken at face value.
//
//   {"format": "mpcal checkpoint", "format_version": 3,
//    "payload_sha256": "<64 hex>", "payload": {...}}
//
// The payload's points are the accumulators' field lists (engine/accumulator.h), every
// field by its name. Release 0.1's checkpoints (format_version 2: a key per part,
// written only when the part held something) still read, into the same state.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "estimators/base/config_error.h"
#include "estimators/base/json_reader.h"
#include "experiments/engine/checkpoint.h"

namespace mpcal::experiments {

// The fingerprint as JSON, and back (checked; also a shard's header, shard_file.h).
nlohmann::json FingerprintJson(const RunFingerprint& fingerprint);
RunFingerprint FingerprintFromJson(const JsonReader& r, const nlohmann::json& j);

std::string CheckpointJson(const Checkpoint& checkpoint);
void WriteCheckpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);

// The checkpoint in `text` (format_version 3 or 2), checked: its format, its
// checksum, the types and ranges of every field, and the counts of every accumulator (ok
// + failed fits = trials of each sensor, moments of no more fits than converged). Throws
// ConfigError naming `source` and what is wrong.
Checkpoint ParseCheckpoint(const std::string& text, const std::string& source);
// Throws ConfigError naming the file when it is missing, unreadable or invalid.
Checkpoint ReadCheckpoint(const std::filesystem::path& path);

}  // namespace mpcal::experiments
