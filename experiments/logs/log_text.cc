#include "experiments/logs/log_text.h"

#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <system_error>

#include "estimators/base/config_error.h"

namespace mpcal::experiments::log_text {
namespace {

constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
constexpr std::size_t kQuotedLength = 40;

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

bool IsLetter(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_';
}

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

std::size_t SkipBlanks(std::string_view s, std::size_t i) {
  while (i < s.size() && IsBlank(s[i])) ++i;
  return i;
}

// The line without its comment and the blanks around what is left.
std::string_view DataOf(std::string_view line) {
  line = line.substr(0, line.find('#'));
  const std::size_t first = SkipBlanks(line, 0);
  std::size_t last = line.size();
  while (last > first && IsBlank(line[last - 1])) --last;
  return line.substr(first, last - first);
}

}  // namespace

LineReader::LineReader(std::string_view text) : rest_(text) {
  if (rest_.starts_with(kByteOrderMark)) rest_.remove_prefix(kByteOrderMark.size());
}

bool LineReader::Next(DataLine& line, const std::string& source) {
  while (!rest_.empty()) {
    if (line_ == INT_MAX) Fail(source, line_, "the file has more than 2^31 - 1 lines");
    ++line_;
    const std::size_t end = rest_.find('\n');
    std::string_view text = rest_.substr(0, end);
    rest_.remove_prefix(end == std::string_view::npos ? rest_.size() : end + 1);
    if (text.ends_with('\r')) text.remove_suffix(1);
    text = DataOf(text);
    if (text.empty()) continue;
    line.text = text;
    line.number = line_;
    return true;
  }
  return false;
}

void SplitFields(std::string_view data, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t i = SkipBlanks(data, 0);
  while (i < data.size()) {
    const std::size_t begin = i;
    while (i < data.size() && !IsBlank(data[i]) && data[i] != ',') ++i;
    fields.push_back(data.substr(begin, i - begin));
    i = SkipBlanks(data, i);
    if (i < data.size() && data[i] == ',') {
      i = SkipBlanks(data, i + 1);
      if (i == data.size()) fields.emplace_back();  // a trailing comma: an empty field
    }
  }
}

bool IsName(std::string_view field) {
  if (field.empty() || !IsLetter(field.front())) return false;
  for (const char c : field) {
    if (!IsLetter(c) && !IsDigit(c)) return false;
  }
  return true;
}

std::string Quoted(std::string_view field) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string text = "'";
  for (std::size_t i = 0; i < field.size() && i < kQuotedLength; ++i) {
    const auto byte = static_cast<unsigned char>(field[i]);
    if (byte >= 0x20 && byte < 0x7F) {
      text += field[i];
    } else {
      text += "\\x";
      text += kHex[byte >> 4];
      text += kHex[byte & 0xF];
    }
  }
  if (field.size() > kQuotedLength) text += "...";
  return text + "'";
}

// The bytes of the file, in one read where its size is known (a pipe is copied
// through).
std::string WholeFile(const std::filesystem::path& path, const std::string& what) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw ConfigError(path.string() + ": cannot read the " + what + " (a folder)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError(path.string() + ": cannot read the " + what + " (" +
                      std::strerror(errno) + ")");
  }
  std::string text;
  const bool regular = std::filesystem::is_regular_file(path, error);
  const std::uintmax_t size = regular ? std::filesystem::file_size(path, error) : 0;
  if (regular && !error) {
    text.resize(size);
    in.read(text.data(), static_cast<std::streamsize>(size));
    if (static_cast<std::uintmax_t>(in.gcount()) == size) return text;
  } else {
    text.assign(std::istreambuf_iterator<char>(in), {});
    if (!in.bad()) return text;
  }
  throw ConfigError(path.string() + ": reading the " + what + " failed");
}

void Fail(const std::string& source, int line, const std::string& reason) {
  throw ConfigError(source + ":" + std::to_string(line) + ": " + reason);
}

}  // namespace mpcal::experiments::log_text
