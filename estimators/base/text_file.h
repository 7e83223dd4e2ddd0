// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Text from outside (a recorded log, a list of intervals or positions, a study or
// calibration file, a checkpoint), checked while it is read: a file that is too
// large, has too many or too long lines, or holds a NUL byte (binary data, a sparse
// or zero-filled file, /dev/zero) is refused once the first offending byte is in,
// never after the whole file is in memory. Every message names the source, what it
// was read as and the limit.
//
// Lines end with LF, CRLF or a lone CR (one line end each).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace mpcal {

struct TextLimits {
  std::uintmax_t max_bytes = 0;
  std::uintmax_t max_lines = 0;
  std::size_t max_line_bytes = 0;  // a line without its end
  // After the message on too many lines, e.g. " (28 h at 100 Hz): split it".
  std::string_view lines_advice;
};

// The checks over text that comes in pieces (in order). Throws ConfigError
// "<source>: ..." naming `what` ("log", "study file") and the limit.
class TextCheck {
 public:
  TextCheck(const TextLimits& limits, std::string source, std::string what);
  void Feed(std::string_view piece);
  // The end of the text (a last line without its end counts as a line).
  void Finish();
  std::uintmax_t bytes() const { return bytes_; }

 private:
  void LineEnd(std::uintmax_t at);
  [[noreturn]] void Fail(const std::string& reason) const;

  TextLimits limits_;
  std::string source_, what_;
  std::uintmax_t bytes_ = 0;
  std::uintmax_t lines_ = 0;       // line ends seen
  std::uintmax_t line_start_ = 0;  // byte offset of the current line
  bool after_cr_ = false;          // the last byte was a CR (a CRLF is one end)
};

// The same checks on text already in memory.
void CheckText(std::string_view text, const TextLimits& limits, const std::string& source,
               const std::string& what);

// The bytes of the file at `path`, read in pieces through a TextCheck. Throws
// ConfigError "<path>: cannot read the <what> (<reason>)" for a folder or a file that
// cannot be opened or read, and the TextCheck's errors; a regular file larger than
// max_bytes is refused by its size once its first piece is read (so a NUL-filled one
// is named as such).
std::string ReadTextFile(const std::filesystem::path& path, const std::string& what,
                         const TextLimits& limits);

}  // namespace mpcal
