// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The text of the files experiments/logs reads (recorded logs, interval lists): lines,
// fields and decimal numbers, with the file's own line numbers for messages.
//
//   - a line ends with LF, CRLF or a lone CR; a UTF-8 byte-order mark at the
//     start of the file is skipped;
//   - '#' starts a comment, to the end of the line (a whole line or after data);
//   - blank lines (nothing but spaces and tabs, after the comment goes) are skipped;
//   - fields are separated by a comma (spaces and tabs around it ignored) or by runs of
//     spaces and tabs, so "1,2", "1, 2" and "1 2" are the same two fields; around a
//     comma a field may be empty (",1", "1,,2", "1,2,"), and is kept, so the caller
//     can name it.

#include <string>
#include <string_view>
#include <vector>

namespace mpcal::experiments::log_text {

// A line that holds data: its text without the end and the comment, and its number in
// the file (1-based, counting comments and blank lines).
struct DataLine {
  std::string_view text;
  int number = 0;
};

class LineReader {
 public:
  explicit LineReader(std::string_view text);
  // The next line with data; false at the end of the text. Throws ConfigError naming
  // `source` past INT_MAX lines (an int counts them).
  bool Next(DataLine& line, const std::string& source);
  // The number of the last line read (0 before the first).
  int last_line() const { return line_; }

 private:
  std::string_view rest_;
  int line_ = 0;
};

// The fields of a data line, as views into it (the vector is reused: cleared first).
void SplitFields(std::string_view data, std::vector<std::string_view>& fields);

// A name: [A-Za-z_][A-Za-z0-9_]*.
bool IsName(std::string_view field);

std::string Quoted(std::string_view field);

// A first line of one field that holds a ';' or a '|': the file uses another
// separator. Throws ConfigError "<source>:<line>: ..." naming it and those read.
void CheckSeparator(const DataLine& line, const std::vector<std::string_view>& fields,
                    const std::string& source);

// Throws ConfigError("<source>:<line>: <reason>").
[[noreturn]] void Fail(const std::string& source, int line, const std::string& reason);

}  // namespace mpcal::experiments::log_text
