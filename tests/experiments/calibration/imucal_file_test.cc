// SPDX-License-Identifier: BSD-3-Clause
// imucal's calibration file (experiments/calibration/imucal_file.h): mpcal's
// correction as K, R, b and back, write -> read -> write the same bytes, and what a
// bad file says.
#include "experiments/calibration/imucal_file.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/base/units.h"
#include "estimators/model/calibration_model.h"

namespace mpcal::experiments {
namespace {

// A count log's accelerometer and gyroscope: lower-triangular T of the paper's
// model, 300 counts per m/s^2 and 100 per deg/s around an offset of 32768.
std::vector<AppliedCalibration> Calibrations() {
  estimators::ParamVector xi;
  xi << 0.004, -0.003, 0.006, 0.1, -0.08, 0.2, 0.0014, -0.0009, 0.0021;
  const estimators::CalibrationModel model(xi);
  AppliedCalibration acc{.sensor = LogSensor::kAccelerometer,
                         .columns = "0,1,2,3",
                         .log_unit = "counts",
                         .offset = Eigen::Vector3d(32770.5, 32760.25, 32781.0),
                         .matrix = model.InverseJacobianObservation() / 300.0,
                         .gravity_mps2 = 9.80665};
  AppliedCalibration gyr = acc;
  gyr.sensor = LogSensor::kGyroscope;
  gyr.columns = "0,4,5,6";
  gyr.matrix = model.InverseJacobianObservation() * DegToRad(1.0) / 100.0;
  return {acc, gyr};
}

TEST(ImucalFile, KTimesRIsTheInverseOfTheCorrectionWithUnitRows) {
  const std::vector<AppliedCalibration> c = Calibrations();
  const ImucalCalibration imucal = ImucalFromCalibrations(c);
  for (const ImucalSensor* s : {&imucal.acc, &imucal.gyr}) {
    EXPECT_TRUE(s->K.isDiagonal(0.0));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(s->R.row(i).norm(), 1.0, 1e-15);
  }
  // The accelerometer in m/s^2: K near 300 counts per m/s^2; the gyroscope in
  // deg/s: K near 100 counts per deg/s. Back to mpcal's M within rounding (a few
  // eps cond(M): 1e-13 relative).
  EXPECT_NEAR(imucal.acc.K(0, 0), 300.0 * 1.004, 1e-9);
  EXPECT_NEAR(imucal.gyr.K(0, 0), 100.0 * 1.004, 1e-9);
  const std::vector<AppliedCalibration> back = AppliedFromImucal(imucal, "f.json");
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t s = 0; s < 2; ++s) {
    EXPECT_LE((back[s].matrix - c[s].matrix).norm(), 1e-13 * c[s].matrix.norm()) << s;
    EXPECT_EQ(back[s].offset, c[s].offset);
    EXPECT_EQ(back[s].sensor, c[s].sensor);
  }
  EXPECT_EQ(imucal.acc.from_unit, "a.u.");
  EXPECT_EQ(imucal.gyr.unit, "deg/s");
}

TEST(ImucalFile, WriteReadWriteIsTheSameBytes) {
  const std::vector<AppliedCalibration> c = Calibrations();
  for (const std::size_t n : {std::size_t{1}, std::size_t{2}}) {
    const std::string once = ImucalJson(ImucalFromCalibrations({c.data(), n}));
    ASSERT_TRUE(IsImucalJson(once));
    const std::string twice = ImucalJson(ParseImucalJson(once, "f.json"));
    EXPECT_EQ(twice, once);
    const nlohmann::json j = nlohmann::json::parse(once);
    EXPECT_EQ(j.at("cal_type"), "Ferraris");
    EXPECT_EQ(j.at("_format_version"), "2.0.0");
    // An accelerometer alone: the gyroscope's units null, not applied.
    EXPECT_EQ(j.at("gyr_unit").is_null(), n == 1);
    EXPECT_EQ(AppliedFromImucal(ParseImucalJson(once, "f.json"), "f.json").size(), n);
  }
  // calibration_file.h's reader takes it too.
  const std::string both = ImucalJson(ImucalFromCalibrations(c));
  EXPECT_EQ(ParseCalibrationFile(both, "f.json").size(), 2u);
}

std::string ErrorOf(const std::string& text) {
  try {
    AppliedFromImucal(ParseImucalJson(text, "cal.json"), "cal.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ImucalFile, BadFilesNameTheKey) {
  const std::string good = ImucalJson(ImucalFromCalibrations(Calibrations()));
  EXPECT_EQ(ErrorOf(good), "");
  const auto with = [&](const std::string& key, const nlohmann::json& value) {
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(good);
    if (value.is_discarded()) {
      j.erase(key);
    } else {
      j[key] = value;
    }
    return j.dump();
  };
  const nlohmann::json gone(nlohmann::json::value_t::discarded);
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {with("K_a", gone), {"'cal.json'", "no key 'K_a'"}},
      {with("b_g", gone), {"no key 'b_g'"}},
      {with("K_ga", gone), {"no key 'K_ga'"}},
      {with("cal_type", "Turntable"), {"cal_type", "Ferraris"}},
      {with("_format_version", "1.0.0"), {"_format_version", "2.x.y"}},
      {with("_format_version", 2), {"_format_version"}},
      {with("R_a", {{1, 0, 0}, {0, 1, 0}}), {"R_a must be 3 rows of 3 numbers"}},
      {with("R_g", {{1, 0, 0}, {0, 1, 0}, {0, 1, 0}}), {"K_g R_g is singular"}},
      {with("b_a", {1, 2}), {"b_a must be a list of 3 numbers"}},
      {with("b_a", {1, "2", 3}), {"b_a must be a finite number"}},
      {with("K_a", {{1, 0.1, 0}, {0, 1, 0}, {0, 0, 1}}),
       {"K_a must be diagonal", "row 0, column 1"}},
      {with("K_g", {{1, 0, 0}, {0, -1, 0}, {0, 0, 1}}),
       {"K_g must be diagonal", "row 1"}},
      {with("acc_unit", "g"), {"acc_unit 'g' must be m/s^2"}},
      {with("gyr_unit", "rpm"), {"gyr_unit 'rpm' must be deg/s or rad/s"}},
      {with("from_acc_unit", 3), {"from_acc_unit must be a string or null"}},
      {with("K_ga", {{0, 0, 0.01}, {0, 0, 0}, {0, 0, 0}}), {"K_ga is not zero"}},
      {"[1]", {"not a JSON object"}},
      {"{\"cal_type\": ", {"not JSON"}},
  };
  for (const auto& [text, parts] : cases) {
    const std::string message = ErrorOf(text);
    ASSERT_FALSE(message.empty()) << text;
    for (const std::string& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos) << part << " in: " << message;
    }
  }
  // Both units null: nothing calibrated.
  nlohmann::ordered_json none = nlohmann::ordered_json::parse(good);
  none["acc_unit"] = nullptr;
  none["gyr_unit"] = nullptr;
  EXPECT_NE(ErrorOf(none.dump()).find("nothing is calibrated"), std::string::npos);
}

}  // namespace
}  // namespace mpcal::experiments
