// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Numbers as a person writes them: plain decimal, read the same way in a study file,
// a --set value and every CSV the suite reads. YAML 1.1 (and yaml-cpp) would read
// 010 as octal 8 and 0x10 as hex 16; here a leading zero is decimal (010 is ten),
// and hex, octal, binary, '_' separators, inf and nan spellings, tags and values
// beyond a double's range are errors with a message, never a silent other number.
//
//   number   [+-]? ( digits [ . digits? ] | . digits ) ( [eE] [+-]? digits )?

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace mpcal {

struct DecimalNumber {
  std::optional<double> value;  // empty: `problem` says why
  std::string problem;          // "" when read, e.g. "is hex: write it in decimal"
};

// A real number; "1e309" is out of range, "1e-400" (below the smallest subnormal) too.
DecimalNumber ParseDecimal(std::string_view text);

// An integer: the digits, or a real in exponent form that is an exact integer
// ("1e6" is a million); within [min, max].
struct DecimalInteger {
  std::optional<std::int64_t> value;
  std::string problem;
};
DecimalInteger ParseDecimalInteger(std::string_view text);

}  // namespace mpcal
