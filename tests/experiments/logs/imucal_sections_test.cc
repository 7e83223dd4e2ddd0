// SPDX-License-Identifier: BSD-3-Clause
// imucal's section list (experiments/logs/imucal_sections.h): the faces as intervals
// of the log's times with their known directions, the rotations kept, and what each
// bad list says.
#include "experiments/logs/imucal_sections.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "estimators/base/config_error.h"

namespace mpcal::experiments {
namespace {

// imucal's example list's form, our numbers; the faces out of their names' order.
constexpr char kList[] = R"({"x_p": {"start": 540, "end": 1271},
 "x_a": {"start": 1620, "end": 2361},
 "y_a": {"start": 2814, "end": 3298},
 "y_p": {"start": 3740, "end": 4152},
 "z_p": {"start": 4522, "end": 4975},
 "z_a": {"start": 5376, "end": 5983},
 "x_rot": {"start": 6770, "end": 7093},
 "y_rot": {"start": 8081, "end": 8405},
 "z_rot": {"start": 9205, "end": 9512}})";

std::string ErrorOf(const std::string& text) {
  try {
    ParseImucalSections(text, "sections.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void ExpectError(const std::string& text, const std::vector<std::string>& parts) {
  const std::string message = ErrorOf(text);
  ASSERT_FALSE(message.empty()) << text;
  for (const std::string& part : parts) {
    EXPECT_NE(message.find(part), std::string::npos) << part << " in: " << message;
  }
}

// imucal: x_p has the x axis up, its accelerometer reading +g on x; x_a -g.
TEST(ImucalSections, FacesInTimeOrderWithTheirDirections) {
  const std::vector<ImucalSection> sections = ParseImucalSections(kList, "s.json");
  ASSERT_EQ(sections.size(), 9u);
  const std::vector<Eigen::Vector3d> d = FaceDirections(sections);
  const std::vector<Eigen::Vector3d> want = {
      Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(),
      Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),  -Eigen::Vector3d::UnitZ()};
  ASSERT_EQ(d.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) EXPECT_EQ(d[k], want[k]) << k;
  EXPECT_EQ(sections[6].name, "x_rot");
  EXPECT_EQ(sections[6].sign, 0);
  EXPECT_EQ(sections[2].line, 3);  // y_a, on the file's third line
  EXPECT_TRUE(IsSectionList("  \n{\"x_p\": 1}"));
  EXPECT_FALSE(IsSectionList("t_start_s,t_end_s\n"));
}

// Sample k is row k of a log with times; t_0 + k / R of one made at a rate, also when
// a reader dropped rows. start inclusive, end exclusive.
TEST(ImucalSections, SamplesBecomeTheLogsTimes) {
  const std::vector<ImucalSection> sections = ParseImucalSections(kList, "s.json");
  std::vector<double> t(10000);
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = 0.5 + 0.01 * static_cast<double>(k);
  const UserIntervalFile rows = FaceIntervals(sections, "s.json", t, std::nullopt, "l");
  ASSERT_EQ(rows.intervals.size(), 6u);
  EXPECT_EQ(rows.intervals[0].start_s, t[540]);
  EXPECT_EQ(rows.intervals[0].end_s, t[1270]);
  EXPECT_EQ(rows.intervals[5].end_s, t[5982]);
  std::vector<double> rate(10000);
  for (std::size_t k = 0; k < rate.size(); ++k) {
    rate[k] = static_cast<double>(k + 100) / 204.8;
  }
  rate.erase(rate.begin() + 600);  // a row dropped inside x_p
  const UserIntervalFile at_rate = FaceIntervals(sections, "s.json", rate, 204.8, "l");
  EXPECT_EQ(at_rate.intervals[0].start_s, 640 / 204.8);
  EXPECT_EQ(at_rate.intervals[0].end_s, 1370 / 204.8);
  EXPECT_EQ(at_rate.intervals[1].start_s, 1720 / 204.8);
  t.resize(5900);
  try {
    FaceIntervals(sections, "s.json", t, std::nullopt, "log.csv");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("s.json:6: section 'z_a': end 5983 is beyond the log 'log.csv'"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("0 to 5899"), std::string::npos) << m;
  }
}

TEST(ImucalSections, BadListsNameTheSectionAndKey) {
  const std::string faces =
      R"("x_p": {"start": 0, "end": 10}, "x_a": {"start": 10, "end": 20},
"y_p": {"start": 20, "end": 30}, "y_a": {"start": 30, "end": 40},
"z_p": {"start": 40, "end": 50})";
  const std::string z_a = R"(, "z_a": {"start": 50, "end": 60})";
  EXPECT_EQ(ErrorOf("{" + faces + z_a + "}"), "");  // the rotations may be absent
  ExpectError("{" + faces + "}", {"no section 'z_a'", "six faces"});
  ExpectError("{" + faces + R"(, "z_a": {"start": 50})" + "}",
              {"section 'z_a'", "no key 'end'"});
  ExpectError("{" + faces + R"(, "z_a": {"end": 60})" + "}", {"no key 'start'"});
  ExpectError("{" + faces + R"(, "z_a": {"start": 60, "end": 60})" + "}",
              {"section 'z_a'", "end 60 must be at least start 60 + 2"});
  ExpectError("{" + faces + R"(, "z_a": {"start": 70, "end": 61})" + "}",
              {"end 61 must be at least start 70"});
  ExpectError("{" + faces + R"(, "z_a": {"start": 45, "end": 60})" + "}",
              {"section 'z_a' (start 45) overlaps section 'z_p' (40 to 50)"});
  ExpectError("{" + faces + z_a + R"(, "x_rot": {"start": 5, "end": 8})" + "}",
              {"section 'x_rot' (start 5) overlaps section 'x_p'"});
  for (const std::string bad : {"50.5", "5e1", "-1", "\"50\"", "null", "1e300",
                                "18446744073709551615", "9007199254740993"}) {
    ExpectError("{" + faces + R"(, "z_a": {"start": )" + bad + R"(, "end": 60})" + "}",
                {"section 'z_a'", "start ", "sample index"});
  }
  ExpectError("{" + faces + R"(, "z_a": {"start": 50, "end": 60, "stop": 1})" + "}",
              {"section 'z_a'", "unknown key 'stop'"});
  ExpectError("{" + faces + R"(, "z_a": [50, 60])" + "}", {"section 'z_a'", "object"});
  ExpectError("{" + faces + z_a + R"(, "w_rot": {"start": 90, "end": 99})" + "}",
              {"unknown section 'w_rot'"});
  ExpectError("[1, 2]", {"sections.json", "JSON object"});
  ExpectError("{\"x_p\": ", {"sections.json", "not JSON"});
  ExpectError(std::string("{\"x_p\"\0}", 8), {"sections.json"});
}

}  // namespace
}  // namespace mpcal::experiments
