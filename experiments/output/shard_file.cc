#include "experiments/output/shard_file.h"

#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "experiments/config/config_error.h"
#include "experiments/config/digest.h"
#include "experiments/engine/block_codec.h"
#include "experiments/output/checkpoint_file.h"
#include "experiments/output/json_reader.h"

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

// Reads the length-prefixed parts of the file front to back.
class Parts {
 public:
  Parts(std::string_view bytes, const JsonReader& r) : bytes_(bytes), r_(r) {}
  std::string_view Next(const char* what) {
    if (bytes_.size() < 8) r_.Fail(std::string("it ends before ") + what);
    std::uint64_t n = 0;
    std::memcpy(&n, bytes_.data(), 8);
    bytes_.remove_prefix(8);
    if (n > bytes_.size()) r_.Fail(std::string("it ends inside ") + what);
    const std::string_view part = bytes_.substr(0, n);
    bytes_.remove_prefix(n);
    return part;
  }
  bool empty() const { return bytes_.empty(); }

 private:
  std::string_view bytes_;
  const JsonReader& r_;
};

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

Shard ParseShard(const std::string& bytes, const std::string& source) {
  const JsonReader r{"shard '" + source + "'", ""};
  if (bytes.size() < kMagic.size() + kTrailerBytes ||
      std::string_view(bytes).substr(0, kMagic.size()) != kMagic) {
    r.Fail("not an mpcal shard (or truncated)");
  }
  const std::string_view body =
      std::string_view(bytes).substr(0, bytes.size() - kTrailerBytes);
  const std::string_view trailer = std::string_view(bytes).substr(body.size());
  if (trailer.substr(0, kTrailerTag.size()) != kTrailerTag || trailer.back() != '\n' ||
      trailer.substr(kTrailerTag.size(), 64) != Sha256Hex(body)) {
    r.Fail("its checksum does not match its content (truncated, edited or damaged)");
  }
  Parts parts(body.substr(kMagic.size()), r);
  const std::string_view header_text = parts.Next("its header");
  json header_json;
  try {
    header_json = json::parse(header_text);
  } catch (const json::exception& e) {
    r.Fail(std::string("its header is not JSON: ") + e.what());
  }
  Shard shard;
  const std::int64_t blocks = HeaderFrom(r, header_json, shard.header);
  // No reserve: the header's count is only a claim until the blocks are read.
  for (std::int64_t k = 0; k < blocks; ++k) {
    try {
      shard.blocks.push_back(DecodeBlockResult(parts.Next("a block")));
    } catch (const std::invalid_argument& e) {
      r.Fail("block " + std::to_string(k) + ": " + e.what());
    }
  }
  if (!parts.empty()) r.Fail("it has bytes after its last block");
  return shard;
}

Shard ReadShard(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / kShardFileName;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("no shard file '" + path.string() + "'");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return ParseShard(bytes.str(), path.string());
}

}  // namespace mpcal::experiments
