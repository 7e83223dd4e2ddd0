// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/base/text_file.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>
#include <utility>

#include "estimators/base/config_error.h"

namespace mpcal {
namespace {

// What a read asks for at a time: a file over its limit costs at most this much more.
constexpr std::size_t kPieceBytes = std::size_t{1} << 20;

}  // namespace

TextCheck::TextCheck(const TextLimits& limits, std::string source, std::string what)
    : limits_(limits), source_(std::move(source)), what_(std::move(what)) {}

// Line ends found by memchr, as a NUL byte is: a few GB/s, so that reading and
// checking a 10^6-row log costs a small part of parsing it.
void TextCheck::Feed(std::string_view piece) {
  const char* data = piece.data();
  const void* nul = std::memchr(data, '\0', piece.size());
  const std::size_t clean =
      nul != nullptr ? static_cast<std::size_t>(static_cast<const char*>(nul) - data)
                     : piece.size();
  const auto next = [&](char c, std::size_t from) {
    const void* at = std::memchr(data + from, c, clean - from);
    return at != nullptr ? static_cast<std::size_t>(static_cast<const char*>(at) - data)
                         : clean;
  };
  std::size_t lf = next('\n', 0), cr = next('\r', 0);
  while (true) {
    const std::size_t end = std::min(lf, cr);  // clean: the line goes on
    if (bytes_ + end - line_start_ > limits_.max_line_bytes) {
      Fail("line " + std::to_string(lines_ + 1) + " is longer than " +
           std::to_string(limits_.max_line_bytes) + " bytes, the most a line of a " +
           what_ + " may have");
    }
    if (end == clean) break;
    const bool crlf = end == lf && (end > 0 ? data[end - 1] == '\r' : after_cr_);
    if (crlf) {
      line_start_ = bytes_ + end + 1;  // the CR ended the line
    } else {
      LineEnd(bytes_ + end);
    }
    if (end == lf) {
      lf = next('\n', end + 1);
    } else {
      cr = next('\r', end + 1);
    }
  }
  if (nul != nullptr) {
    Fail("binary or NUL data (a NUL byte at byte " + std::to_string(bytes_ + clean) +
         ", line " + std::to_string(lines_ + 1) + "): a " + what_ + " is text");
  }
  if (!piece.empty()) after_cr_ = piece.back() == '\r';
  bytes_ += piece.size();
  if (bytes_ > limits_.max_bytes) {
    Fail("more than " + std::to_string(limits_.max_bytes) + " bytes, the most a " +
         what_ + " may have");
  }
}

void TextCheck::Finish() {
  if (bytes_ > line_start_) LineEnd(bytes_);
}

void TextCheck::LineEnd(std::uintmax_t at) {
  ++lines_;
  line_start_ = at + 1;
  if (lines_ > limits_.max_lines) {
    Fail("more than " + std::to_string(limits_.max_lines) + " lines, the most a " +
         what_ + " may have" + std::string(limits_.lines_advice));
  }
}

void TextCheck::Fail(const std::string& reason) const {
  throw ConfigError(source_ + ": " + reason);
}

void CheckText(std::string_view text, const TextLimits& limits, const std::string& source,
               const std::string& what) {
  TextCheck check(limits, source, what);
  check.Feed(text);
  check.Finish();
}

std::string ReadTextFile(const std::filesystem::path& path, const std::string& what,
                         const TextLimits& limits) {
  const std::string name = path.string();
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw ConfigError(name + ": cannot read the " + what + " (a folder)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError(name + ": cannot read the " + what + " (" + std::strerror(errno) +
                      ")");
  }
  const bool regular = std::filesystem::is_regular_file(path, error);
  const std::uintmax_t size = regular ? std::filesystem::file_size(path, error) : 0;
  const bool sized = regular && !error;
  std::string text;
  if (sized && size <= limits.max_bytes) {
    text.reserve(static_cast<std::size_t>(size) + kPieceBytes);  // no copy at the end
  }
  TextCheck check(limits, name, what);
  while (in) {
    const std::size_t old = text.size();
    text.resize(old + kPieceBytes);
    in.read(text.data() + old, static_cast<std::streamsize>(kPieceBytes));
    text.resize(old + static_cast<std::size_t>(in.gcount()));
    check.Feed(std::string_view(text).substr(old));
    if (old == 0 && sized && size > limits.max_bytes) {
      throw ConfigError(name + ": " + std::to_string(size) + " bytes, more than the " +
                        std::to_string(limits.max_bytes) + " a " + what + " may have");
    }
  }
  if (in.bad()) {
    throw ConfigError(name + ": reading the " + what + " failed (" +
                      std::strerror(errno) + ")");
  }
  check.Finish();
  return text;
}

}  // namespace mpcal
