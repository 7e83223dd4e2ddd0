// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A bad study file, --set override, command-line value or input file: the message
// names the file (and line where known), the key, the value and the constraint. The
// CLI prints it as "mpcal: error: ..." and exits 2.

#include <stdexcept>

namespace mpcal {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mpcal
