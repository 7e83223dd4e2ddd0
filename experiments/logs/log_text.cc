// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/logs/log_text.h"

#include <charconv>
#include <climits>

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
    const std::size_t end = rest_.find_first_of("\r\n");
    std::string_view text = rest_.substr(0, end);
    if (end == std::string_view::npos) {
      rest_ = {};
    } else {  // CRLF is one end
      rest_.remove_prefix(rest_.compare(end, 2, "\r\n") == 0 ? end + 2 : end + 1);
    }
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

void CheckSeparator(const DataLine& line, const std::vector<std::string_view>& fields,
                    const std::string& source) {
  const std::size_t at = line.text.find_first_of(";|");
  if (fields.size() != 1 || at == std::string_view::npos) return;
  Fail(source, line.number,
       "one field, " + Quoted(line.text) + ": the file seems to use '" + line.text[at] +
           "' between fields; fields are separated by a comma or by spaces and tabs "
           "(replace each '" +
           line.text[at] + "' by ',')");
}

void Fail(const std::string& source, int line, const std::string& reason) {
  throw ConfigError(source + ":" + std::to_string(line) + ": " + reason);
}

}  // namespace mpcal::experiments::log_text
