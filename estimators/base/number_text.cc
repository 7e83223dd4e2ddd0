// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/base/number_text.h"

#include <array>
#include <charconv>
#include <cmath>

namespace mpcal {

std::string NumberText(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::array<char, 32> buffer{};  // the shortest round trip of a double fits in 24
  const auto [end, error] =
      std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), error == std::errc() ? end : buffer.data());
}

std::string VectorText(const Eigen::Vector3d& v) {
  return "(" + NumberText(v.x()) + ", " + NumberText(v.y()) + ", " + NumberText(v.z()) +
         ")";
}

}  // namespace mpcal
