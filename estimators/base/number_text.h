// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Numbers in messages: the shortest text that reads back as the same double ("0.05",
// "1e-09", "-inf", "nan"), so a message shows the value that was rejected, not a
// rounding of it. Every message of mpcal formats doubles with these (never
// std::to_string, which prints six fixed decimals: 1e-9 as "0.000000").

#include <Eigen/Core>
#include <string>

namespace mpcal {

std::string NumberText(double value);
// "(x, y, z)".
std::string VectorText(const Eigen::Vector3d& v);

}  // namespace mpcal
