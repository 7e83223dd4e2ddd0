// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Units at the boundary of the study file and the reports: SI inside the code, the
// units of the keys (_mg, _dps, _deg, _ppm) outside. Converted once, here.

#include <numbers>

namespace mpcal {

inline constexpr double kStandardGravityMps2 = 9.80665;  // 1 g, defines 1 mg
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;
inline constexpr double kPpm = 1e-6;
inline constexpr double kEarthRateRadPerS = 7.292115e-5;  // WGS 84

inline constexpr double MilliGToMps2(double mg) {
  return mg * 1e-3 * kStandardGravityMps2;
}
inline constexpr double MpsToMilliG(double mps2) {
  return mps2 / (1e-3 * kStandardGravityMps2);
}
inline constexpr double DegToRad(double deg) { return deg * kRadPerDeg; }
inline constexpr double RadToDeg(double rad) { return rad * kDegPerRad; }

}  // namespace mpcal
