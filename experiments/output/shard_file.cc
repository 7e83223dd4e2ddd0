// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/output/shard_file.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "estimators/base/config_error.h"
#include "estimators/base/digest.h"
#include "estimators/base/json_reader.h"
#include "experiments/engine/block_codec.h"
#include "experiments/output/checkpoint_file.h"

namespace mpcal::experiments {
namespace {

using nlohmann::json;

constexpr std::string_view kMagic = "mpcal shard\n";
constexpr char kFormat[] = "mpcal shard";
constexpr int kFormatVersion = 1;
constexpr std::string_view kTrailerTag = "sha256 ";
constexpr std::size_t kTrailerBytes = 7 + 64 + 1;  // "sha256 " + hex + "\n"

void PutLength(std::uint64_t n, std::string& out) {
  char bytes[8];
  std::memcpy(bytes, &n, 8);
  out.append(bytes, 8);
}

json HeaderJson(const ShardHeader& h, std::int64_t blocks) {
  return {{"format", kFormat},
          {"format_version", kFormatVersion},
          {"fingerprint", FingerprintJson(h.fingerprint)},
          {"config_path", h.config_path},
          {"overrides", h.overrides},
          {"study_command", h.study_command},
          {"shard", h.shard.index},
          {"shards", h.shard.count},
          {"study_blocks", h.study_blocks},
          {"blocks", blocks},
          {"invocations", h.invocations},
          {"wall_seconds", h.wall_seconds}};
}

// The header's fields, checked; returns the number of blocks the file holds.
std::int64_t HeaderFrom(const JsonReader& r, const json& j, ShardHeader& h) {
  if (!j.is_object() || !j.contains("format") || j.at("format") != kFormat) {
    r.Fail("not an mpcal shard");
  }
  if (r.Count(r.At(j, "format_version"), "format_version") != kFormatVersion) {
    r.Fail("format_version must be " + std::to_string(kFormatVersion) +
           " (made by another version of mpcal)");
  }
  h.fingerprint = FingerprintFromJson(r, r.At(j, "fingerprint"));
  h.config_path = r.Text(r.At(j, "config_path"), "config_path");
  const json& overrides = r.At(j, "overrides");
  if (!overrides.is_array()) r.Fail("overrides must be a list");
  for (const json& o : overrides) h.overrides.push_back(r.Text(o, "an override"));
  h.study_command = r.Text(r.At(j, "study_command"), "study_command");
  h.shard.count = r.Count(r.At(j, "shards"), "shards", 1, kMaxShards);
  h.shard.index = r.Count(r.At(j, "shard"), "shard", 1, h.shard.count);
  h.study_blocks = r.Count(r.At(j, "study_blocks"), "study_blocks", 1);
  h.invocations = static_cast<int>(
      r.Count(r.At(j, "invocations"), "invocations", 1, std::numeric_limits<int>::max()));
  h.wall_seconds = r.Finite(r.At(j, "wall_seconds"), "wall_seconds");
  return r.Count(r.At(j, "blocks"), "blocks", 0, h.shard.BlocksOf(h.study_blocks));
}

constexpr std::size_t kChunkBytes = std::size_t{1} << 20;  // of the checksum's pass

}  // namespace

std::int64_t ShardSpec::BlocksOf(std::int64_t study_blocks) const {
  return study_blocks >= index ? (study_blocks - index) / count + 1 : 0;
}

ShardSpec ParseShardSpec(const std::string& text) {
  const auto fail = [&] {
    throw ConfigError("--shard '" + text +
                      "': expected I/N, the shard I of N with 1 <= I <= N <= " +
                      std::to_string(kMaxShards) + " (e.g. --shard 3/8)");
  };
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) fail();
  const auto number = [&](std::string_view digits) {
    if (digits.empty() || digits.size() > 7 ||
        digits.find_first_not_of("0123456789") != std::string_view::npos) {
      fail();
    }
    return std::stoll(std::string(digits));
  };
  const ShardSpec spec{number(std::string_view(text).substr(0, slash)),
                       number(std::string_view(text).substr(slash + 1))};
  if (spec.index < 1 || spec.index > spec.count || spec.count > kMaxShards) fail();
  return spec;
}

void AppendShardBlock(const BlockResult& result, int sensors,
                      std::string& blocks_encoded) {
  std::string block;
  AppendBlockResult(result, sensors, block);
  PutLength(block.size(), blocks_encoded);
  blocks_encoded += block;
}

std::string ShardBytes(const ShardHeader& header, std::int64_t blocks,
                       const std::string& blocks_encoded) {
  std::string out(kMagic);
  const std::string header_text = HeaderJson(header, blocks).dump();
  PutLength(header_text.size(), out);
  out += header_text;
  out += blocks_encoded;
  const std::string digest = Sha256Hex(out);
  out.append(kTrailerTag).append(digest).append("\n");
  return out;
}

ShardReader::ShardReader(std::unique_ptr<std::istream> in, std::string source)
    : in_(std::move(in)), source_(std::move(source)) {
  in_->seekg(0, std::ios::end);
  const std::streamoff size = in_->tellg();
  if (!*in_ || size < static_cast<std::streamoff>(kMagic.size() + kTrailerBytes)) {
    Fail("not an mpcal shard (or truncated)");
  }
  body_end_ = size - static_cast<std::streamoff>(kTrailerBytes);
  // The format first: another file (a NUL-filled or sparse one) is refused at once,
  // before its whole length is digested.
  in_->seekg(0);
  if (Read(kMagic.size(), "its format") != kMagic) Fail("not an mpcal shard");
  CheckChecksum();
  in_->seekg(static_cast<std::streamoff>(kMagic.size()));
  json header_json;
  try {
    header_json = json::parse(Read(ReadLength("its header"), "its header"));
  } catch (const json::exception& e) {
    Fail(std::string("its header is not JSON: ") + e.what());
  }
  const JsonReader r{"shard '" + source_ + "'", ""};
  blocks_ = HeaderFrom(r, header_json, header_);
  CheckBlockLengths();
}

void ShardReader::Fail(const std::string& what) const {
  throw ConfigError("shard '" + source_ + "' is invalid: " + what);
}

std::string ShardReader::Read(std::uint64_t n, const char* what) {
  if (!*in_ || static_cast<std::uint64_t>(body_end_ - in_->tellg()) < n) {
    Fail(std::string("it ends inside ") + what);
  }
  std::string bytes(static_cast<std::size_t>(n), '\0');
  in_->read(bytes.data(), static_cast<std::streamsize>(n));
  if (!*in_) Fail(std::string("it could not be read (") + what + ")");
  return bytes;
}

std::uint64_t ShardReader::ReadLength(const char* what) {
  const std::string bytes = Read(8, what);
  std::uint64_t n = 0;
  std::memcpy(&n, bytes.data(), 8);
  return n;
}

void ShardReader::CheckChecksum() {
  Sha256 digest;
  in_->seekg(0);
  std::string chunk;
  for (std::streamoff left = body_end_; left > 0;) {
    chunk.resize(static_cast<std::size_t>(std::min<std::streamoff>(left, kChunkBytes)));
    in_->read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    if (!*in_) Fail("it could not be read");
    digest.Update(chunk);
    left -= static_cast<std::streamoff>(chunk.size());
  }
  std::string trailer(kTrailerBytes, '\0');
  in_->read(trailer.data(), static_cast<std::streamsize>(trailer.size()));
  const std::string_view t = trailer;
  if (!*in_ || t.substr(0, kTrailerTag.size()) != kTrailerTag || t.back() != '\n' ||
      t.substr(kTrailerTag.size(), 64) != digest.Hex()) {
    Fail("its checksum does not match its content (truncated, edited or damaged)");
  }
}

// Every block's length fits, and the last ends where the trailer begins; then back
// to the first block. (The header's count is only a claim until this walk.)
void ShardReader::CheckBlockLengths() {
  const std::streamoff first = in_->tellg();
  for (std::int64_t k = 0; k < blocks_; ++k) {
    const std::uint64_t n = ReadLength("a block's length");
    if (static_cast<std::uint64_t>(body_end_ - in_->tellg()) < n) {
      Fail("it ends inside block " + std::to_string(k));
    }
    in_->seekg(static_cast<std::streamoff>(n), std::ios::cur);
  }
  if (in_->tellg() != body_end_) Fail("it has bytes after its last block");
  in_->seekg(first);
}

BlockResult ShardReader::Next() {
  if (read_ >= blocks_) Fail("a block past its last was asked for");
  const std::string bytes = Read(ReadLength("a block's length"), "a block");
  try {
    ++read_;
    return DecodeBlockResult(bytes);
  } catch (const std::invalid_argument& e) {
    Fail("block " + std::to_string(read_ - 1) + ": " + e.what());
  }
}

namespace {

Shard ReadWhole(ShardReader reader) {
  Shard shard{reader.header(), {}};
  for (std::int64_t k = 0; k < reader.blocks(); ++k)
    shard.blocks.push_back(reader.Next());
  return shard;
}

}  // namespace

Shard ParseShard(const std::string& bytes, const std::string& source) {
  return ReadWhole(ShardReader(std::make_unique<std::istringstream>(bytes), source));
}

ShardReader OpenShard(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / kShardFileName;
  auto in = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*in) {
    throw ConfigError("no shard file '" + path.string() + "'" +
                      (std::filesystem::exists(path)
                           ? " that can be opened (too many open files? ulimit -n)"
                           : ""));
  }
  return ShardReader(std::move(in), path.string());
}

Shard ReadShard(const std::filesystem::path& dir) { return ReadWhole(OpenShard(dir)); }

}  // namespace mpcal::experiments
