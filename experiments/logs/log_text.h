// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The text of the files experiments/logs reads (recorded logs, interval lists): lines,
// fields and decimal numbers, with the file's own line numbers for messages.
//
//   - a line ends with LF, CRLF or a lone CR; a UTF-8 byte-order mark at the
//     start of the file is skipped;
//   - '#' starts a comment, to the end of the line (a whole line or after data);
//   - blank lines (nothing but spaces and tabs, after the comment goes) are skipped;
//   - fields are separated by the file's separator, a comma or a semicolon (spaces and
//     tabs around it ignored), or by runs of spaces and tabs, so "1,2", "1, 2" and
//     "1 2" are the same two fields; around a separator a field may be empty (",1",
//     "1,,2", "1,2,"), and is kept, so the caller can name it. A file uses ';' when
//     its first data line holds one (SeparatorOf), and then no ',' anywhere
//     (CheckSeparatorUse: a decimal comma is refused, the decimal point is '.');
//   - a field in double quotes ("t", "ax [g]") is what the quotes hold; a name followed
//     by a unit in brackets ("w_RS_S_x [rad s^-1]") is one field, blanks and all.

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
  // The last line before the one Next returned that held only a comment: what follows
  // its '#' (a header written as a comment, "#timestamp [ns],w_RS_S_x [rad s^-1],...");
  // text empty when there was none.
  const DataLine& comment_before() const { return comment_; }

 private:
  std::string_view rest_;
  int line_ = 0;
  DataLine comment_;
};

// The separator of a file, from its first data line: ';' when that line holds one,
// else ','.
char SeparatorOf(const DataLine& first);

// The fields of a data line, as views into it (the vector is reused: cleared first),
// between `separator` (',' or ';') or runs of blanks.
void SplitFields(std::string_view data, std::vector<std::string_view>& fields,
                 char separator = ',');

// A data line of a file whose separator is `separator`: one with the other separator
// in it throws ConfigError "<source>:<line>: ..." naming it (in a ';' file a ',' between
// digits of a line with a ';' is a decimal comma, and says so).
void CheckSeparatorUse(const DataLine& line, char separator, const std::string& source);

// A header field: a name, and the unit in brackets after it when there is one
// ("timestamp [ns]": "timestamp" and "ns"; "ax": "ax" and "").
struct HeaderField {
  std::string_view name;
  std::string_view unit;
};
// The field as a header field; false when it is none (not a name, a unit empty or
// holding a bracket, anything after the ']').
bool ParseHeaderField(std::string_view field, HeaderField& parsed);

// A name: [A-Za-z_][A-Za-z0-9_]*.
bool IsName(std::string_view field);

std::string Quoted(std::string_view field);

// A first line of one field that holds a ';' or a '|': the file uses another
// separator (the lists of intervals, which take ',' and blanks only). Throws ConfigError
// "<source>:<line>: ..." naming it and those read.
void CheckSeparator(const DataLine& line, const std::vector<std::string_view>& fields,
                    const std::string& source);

// Throws ConfigError("<source>:<line>: <reason>").
[[noreturn]] void Fail(const std::string& source, int line, const std::string& reason);

}  // namespace mpcal::experiments::log_text
