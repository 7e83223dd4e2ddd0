// SPDX-License-Identifier: BSD-3-Clause
// The targets of `mpcal plan`: every key form and unit read to SI, every kind of bad
// text refused naming it.
#include "experiments/studies/plan_target.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/base/units.h"

namespace mpcal::experiments::testing {
namespace {

// One rounding of the product value * si_per_unit, and of the unit's own constant.
constexpr double kRelative = 4e-16;

void ExpectTarget(const std::string& text, sim::SensorKind sensor,
                  std::vector<int> indices, double limit_si) {
  const PlanTarget t = ParsePlanTarget(text);
  EXPECT_EQ(t.sensor, sensor) << text;
  EXPECT_EQ(t.indices, indices) << text;
  EXPECT_NEAR(t.limit_si, limit_si, kRelative * limit_si) << text;
  EXPECT_EQ(t.text, text);
}

TEST(ParsePlanTarget, ReadsEveryParameterForAllAxesOrOne) {
  using sim::SensorKind;
  ExpectTarget("accelerometer.nonorthogonality<=0.01deg", SensorKind::kAccelerometer,
               {6, 7, 8}, DegToRad(0.01));
  ExpectTarget("accelerometer.scale_factor<=50ppm", SensorKind::kAccelerometer, {0, 1, 2},
               50e-6);
  ExpectTarget("accelerometer.scale_factor.y<=50ppm", SensorKind::kAccelerometer, {1},
               50e-6);
  ExpectTarget("accelerometer.bias<=0.5mg", SensorKind::kAccelerometer, {3, 4, 5},
               MilliGToMps2(0.5));
  ExpectTarget("accelerometer.bias.z<=0.0049m/s^2", SensorKind::kAccelerometer, {5},
               0.0049);
  ExpectTarget("gyroscope.bias<=0.005dps", SensorKind::kGyroscope, {3, 4, 5},
               DegToRad(0.005));
  ExpectTarget("gyroscope.bias.x<=18deg/h", SensorKind::kGyroscope, {3},
               DegToRad(18.0) / 3600.0);
  ExpectTarget("gyroscope.nonorthogonality.zx<=36arcsec", SensorKind::kGyroscope, {8},
               DegToRad(0.01));
}

TEST(ParsePlanTarget, ReadsOtherSpellingsOfTheSameLimit) {
  const double ppm50 = 50e-6;
  for (const char* text :
       {"accelerometer.scale_factor<=50ppm", "accelerometer.scale_factor<=0.005%",
        "accelerometer.scale_factor<=5e-5", "accelerometer.scale_factor<=50 ppm",
        "accelerometer.scale_factor<=.00005"}) {
    EXPECT_NEAR(ParsePlanTarget(text).limit_si, ppm50, kRelative * ppm50) << text;
  }
  EXPECT_NEAR(ParsePlanTarget("accelerometer.bias<=500ug").limit_si, MilliGToMps2(0.5),
              kRelative * MilliGToMps2(0.5));
  EXPECT_NEAR(ParsePlanTarget("accelerometer.bias<=0.0005g").limit_si, MilliGToMps2(0.5),
              kRelative * MilliGToMps2(0.5));
  // mrad is not rad with a prefix of digits: the longer unit wins.
  EXPECT_NEAR(ParsePlanTarget("gyroscope.nonorthogonality<=2mrad").limit_si, 2e-3,
              kRelative * 2e-3);
}

std::string Refusal(const std::string& text) {
  try {
    ParsePlanTarget(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ParsePlanTarget, RefusesBadTextNamingItAndWhy) {
  const auto expect = [](const std::string& text, const std::string& why) {
    const std::string message = Refusal(text);
    EXPECT_NE(message.find("'" + text + "'"), std::string::npos) << message;
    EXPECT_NE(message.find(why), std::string::npos) << text << ": " << message;
  };
  expect("accelerometer.bias=0.5mg", "no '<='");
  expect("accelerometer.bias<0.5mg", "no '<='");
  expect("accelerometer.bias>=0.5mg", "no '<='");
  expect("accelerometer.bais<=0.5mg", "did you mean 'accelerometer.bias'");
  expect("acelerometer.bias.x<=0.5mg", "did you mean 'accelerometer.bias.x'");
  expect("gyroscope.nonorthogonality.x<=0.01deg", "unknown key");
  expect("magnetometer.bias<=1mg", "unknown key");
  expect("accelerometer.bias<=0.5dps", "not a number with a unit");
  expect("gyroscope.bias<=0.5mg", "not a number with a unit");
  expect("accelerometer.bias<=0.5", "no unit");
  expect("accelerometer.nonorthogonality<=0.01", "no unit");
  expect("accelerometer.bias<=0mg", "must be > 0");
  expect("accelerometer.bias<=-1mg", "must be > 0");
  expect("accelerometer.bias<=0x10mg", "hex");
  expect("accelerometer.bias<=mg", "");
  expect("accelerometer.bias<=1e400mg", "");
  expect("", "no '<='");
}

TEST(ScaledTarget, HalvesTheLimitInItsOwnUnit) {
  const PlanTarget t = ScaledTarget(ParsePlanTarget("gyroscope.bias<=0.005dps"), 0.5);
  EXPECT_EQ(t.text, "gyroscope.bias<=0.0025dps");
  EXPECT_NEAR(t.limit_si, DegToRad(0.0025), kRelative * DegToRad(0.0025));
}

}  // namespace
}  // namespace mpcal::experiments::testing
