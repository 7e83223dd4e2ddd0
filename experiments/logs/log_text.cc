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

// What follows the '#' of a line that holds only a comment, without the blanks around
// it; empty for any other line.
std::string_view CommentOf(std::string_view line) {
  const std::size_t first = SkipBlanks(line, 0);
  if (first == line.size() || line[first] != '#') return {};
  line.remove_prefix(first + 1);
  const std::size_t begin = SkipBlanks(line, 0);
  std::size_t end = line.size();
  while (end > begin && IsBlank(line[end - 1])) --end;
  return line.substr(begin, end - begin);
}

bool LineReader::Next(DataLine& line, const std::string& source) {
  comment_ = {};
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
    if (const std::string_view comment = CommentOf(text); !comment.empty()) {
      comment_ = {.text = comment, .number = line_};
    }
    text = DataOf(text);
    if (text.empty()) continue;
    line.text = text;
    line.number = line_;
    return true;
  }
  return false;
}

char SeparatorOf(const DataLine& first) {
  return first.text.find(';') == std::string_view::npos ? ',' : ';';
}

namespace {

// The end of the field that starts at `i`: at the closing quote of a quoted field (or
// the end of the data when it has none, so that the field keeps its opening quote and
// reads as what it is), else at a blank or the separator, and past a unit in
// brackets after a name ("ax [m s^-2]").
std::size_t FieldEnd(std::string_view data, std::size_t i, char separator) {
  while (i < data.size() && !IsBlank(data[i]) && data[i] != separator) ++i;
  const std::size_t bracket = SkipBlanks(data, i);
  if (bracket < data.size() && data[bracket] == '[') {
    const std::size_t close = data.find(']', bracket);
    return close == std::string_view::npos ? data.size() : close + 1;
  }
  return i;
}

}  // namespace

void SplitFields(std::string_view data, std::vector<std::string_view>& fields,
                 char separator) {
  fields.clear();
  std::size_t i = SkipBlanks(data, 0);
  while (i < data.size()) {
    const std::size_t close =
        data[i] == '"' ? data.find('"', i + 1) : std::string_view::npos;
    if (close != std::string_view::npos) {  // "..." is what the quotes hold
      fields.push_back(data.substr(i + 1, close - i - 1));
      i = close + 1;
    } else {
      const std::size_t end = FieldEnd(data, i, separator);
      fields.push_back(data.substr(i, end - i));
      i = end;
    }
    i = SkipBlanks(data, i);
    if (i < data.size() && data[i] == separator) {
      i = SkipBlanks(data, i + 1);
      if (i == data.size()) fields.emplace_back();  // a trailing separator: empty field
    }
  }
}

void CheckSeparatorUse(const DataLine& line, char separator, const std::string& source) {
  const char other = separator == ';' ? ',' : ';';
  const std::size_t at = line.text.find(other);
  if (at == std::string_view::npos) return;
  const bool between_digits = at > 0 && at + 1 < line.text.size() &&
                              IsDigit(line.text[at - 1]) && IsDigit(line.text[at + 1]);
  const bool has_separator = line.text.find(separator) != std::string_view::npos;
  if (separator == ';' && between_digits && has_separator) {
    Fail(source, line.number,
         "a decimal comma in " + Quoted(line.text) +
             ": numbers are read with a decimal point (write 0.5, not 0,5)");
  }
  Fail(source, line.number,
       std::string("'") + other + "' in " + Quoted(line.text) +
           ": the file separates its fields by '" + separator +
           "' (as its first line does), and one file uses one separator");
}

bool ParseHeaderField(std::string_view field, HeaderField& parsed) {
  std::size_t end = 0;
  while (end < field.size() && field[end] != '[' && !IsBlank(field[end])) ++end;
  parsed.name = field.substr(0, end);
  parsed.unit = {};
  if (!IsName(parsed.name)) return false;
  const std::size_t open = SkipBlanks(field, end);
  if (open == field.size()) return true;
  if (field[open] != '[' || field.back() != ']') return false;
  const std::string_view inside = field.substr(open + 1, field.size() - open - 2);
  const std::size_t first = SkipBlanks(inside, 0);
  std::size_t last = inside.size();
  while (last > first && IsBlank(inside[last - 1])) --last;
  parsed.unit = inside.substr(first, last - first);
  return !parsed.unit.empty() &&
         parsed.unit.find_first_of("[]") == std::string_view::npos;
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
