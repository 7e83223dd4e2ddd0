// SPDX-License-Identifier: BSD-3-Clause
// The YAML readers, on small documents of their own: each reader's
// value, and each failure's exact message (place, key, value, constraint).
#include "experiments/config/config_yaml.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"

namespace mpcal::experiments::config_yaml {
namespace {

// A document of `text` named "t.yaml"; `overrides` name the keys given outside it.
struct Doc {
  explicit Doc(const std::string& text, std::vector<Override> overrides = {})
      : root(YAML::Load(text)), document("t.yaml", root, std::move(overrides)) {}
  Field Child(std::string_view key) const { return document.Root().Child(key); }

  YAML::Node root;
  Document document;
};

// The message of the ConfigError `read` throws ("" and a failure if none).
std::string ErrorOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError";
  return "";
}

constexpr NumberRule kPositive{[](double x) { return x > 0.0; }, "must be > 0"};

TEST(ConfigYaml, ReadNumber) {
  const Doc d("a: 1.5\nb: -1\nc: \"1.5\"\nd: .nan\ne: [1]\nf: 1e999\n");
  EXPECT_EQ(ReadNumber(d.Child("a"), kPositive), 1.5);
  EXPECT_EQ(ReadNumber(d.Child("b"), kAnyFinite), -1.0);
  EXPECT_EQ(ErrorOf([&] { ReadNumber(d.Child("b"), kPositive); }),
            "t.yaml:2: key 'b': value '-1' must be > 0");
  EXPECT_EQ(ErrorOf([&] { ReadNumber(d.Child("c"), kAnyFinite); }),
            "t.yaml:3: key 'c': value '\"1.5\"': expected a number");
  EXPECT_EQ(ErrorOf([&] { ReadNumber(d.Child("d"), kAnyFinite); }),
            "t.yaml:4: key 'd': value '.nan' must be finite");
  EXPECT_EQ(ErrorOf([&] { ReadNumber(d.Child("e"), kAnyFinite); }),
            "t.yaml:5: key 'e': value '[1]': expected a number");
  // Beyond the range of a double: said so.
  EXPECT_EQ(ErrorOf([&] { ReadNumber(d.Child("f"), kAnyFinite); }),
            "t.yaml:6: key 'f': value '1e999' is out of the range of a double (about "
            "1e-308 to 1e308)");
  EXPECT_EQ(ErrorOf([&] { ReadNumber(d.Child("g"), kAnyFinite); }),
            "t.yaml: key 'g': missing (required)");
}

TEST(ConfigYaml, ReadInteger) {
  const Doc d("a: 7\nb: 1.5\nc: 11\nd: -1\ne: \"3\"\n");
  EXPECT_EQ(ReadInteger(d.Child("a"), 0, 10), 7);
  EXPECT_EQ(ReadInteger(d.Child("a"), 7, 7), 7);
  EXPECT_EQ(ErrorOf([&] { ReadInteger(d.Child("b"), 0, 10); }),
            "t.yaml:2: key 'b': value '1.5' must be an integer in [0, 10]");
  EXPECT_EQ(ErrorOf([&] { ReadInteger(d.Child("c"), 0, 10); }),
            "t.yaml:3: key 'c': value '11' must be an integer in [0, 10]");
  EXPECT_EQ(ErrorOf([&] {
              ReadInteger(d.Child("d"), 0, std::numeric_limits<std::int64_t>::max());
            }),
            "t.yaml:4: key 'd': value '-1' must be an integer >= 0");
  EXPECT_EQ(ErrorOf([&] { ReadInteger(d.Child("e"), 0, 10); }),
            "t.yaml:5: key 'e': value '\"3\"' must be an integer in [0, 10]");
  EXPECT_EQ(ErrorOf([&] { ReadInteger(d.Child("f"), 0, 10); }),
            "t.yaml: key 'f': missing (required)");
}

TEST(ConfigYaml, ReadBool) {
  const Doc d("a: true\nb: false\nc: 1\nd: \"true\"\n");
  EXPECT_TRUE(ReadBool(d.Child("a")));
  EXPECT_FALSE(ReadBool(d.Child("b")));
  EXPECT_EQ(ErrorOf([&] { ReadBool(d.Child("c")); }),
            "t.yaml:3: key 'c': value '1' must be true or false");
  EXPECT_EQ(ErrorOf([&] { ReadBool(d.Child("d")); }),
            "t.yaml:4: key 'd': value '\"true\"' must be true or false");
}

TEST(ConfigYaml, ReadVector3) {
  const Doc d(
      "a: [1, -2, 3.5]\nb: [1, 2]\nc: 5\nd: [1, x, 3]\ne:\n  - 1\n  - -1\n  - 1\n");
  EXPECT_EQ(ReadVector3(d.Child("a"), kAnyFinite), Eigen::Vector3d(1, -2, 3.5));
  EXPECT_EQ(ErrorOf([&] { ReadVector3(d.Child("a"), kPositive); }),
            "t.yaml:1: key 'a[1]': value '-2' must be > 0");
  EXPECT_EQ(
      ErrorOf([&] { ReadVector3(d.Child("b"), kAnyFinite); }),
      "t.yaml:2: key 'b': value '[1, 2]': expected a list of 3 numbers, got 2 items");
  EXPECT_EQ(ErrorOf([&] { ReadVector3(d.Child("c"), kAnyFinite); }),
            "t.yaml:3: key 'c': value '5': expected a list of 3 numbers");
  EXPECT_EQ(ErrorOf([&] { ReadVector3(d.Child("d"), kAnyFinite); }),
            "t.yaml:4: key 'd[1]': value 'x': expected a number");
  // A block list: the item's own line.
  EXPECT_EQ(ErrorOf([&] { ReadVector3(d.Child("e"), kPositive); }),
            "t.yaml:7: key 'e[1]': value '-1' must be > 0");
}

enum class Colour { kRed, kGreen };
constexpr Choice<Colour> kColours[] = {{"red", Colour::kRed}, {"green", Colour::kGreen}};

TEST(ConfigYaml, ReadChoice) {
  const Doc d("a: green\nb: gren\nc: blue\nd: [red]\n");
  EXPECT_EQ(ReadChoice<Colour>(d.Child("a"), kColours), Colour::kGreen);
  EXPECT_EQ(ErrorOf([&] { ReadChoice<Colour>(d.Child("b"), kColours); }),
            "t.yaml:2: key 'b': value 'gren' must be one of red, green; did you mean "
            "'green'?");
  EXPECT_EQ(ErrorOf([&] { ReadChoice<Colour>(d.Child("c"), kColours); }),
            "t.yaml:3: key 'c': value 'blue' must be one of red, green");
  EXPECT_EQ(ErrorOf([&] { ReadChoice<Colour>(d.Child("d"), kColours); }),
            "t.yaml:4: key 'd': value '[red]': expected a string");
  EXPECT_EQ(ErrorOf([&] { ReadChoice<Colour>(d.Child("e"), kColours); }),
            "t.yaml: key 'e': missing (required)");
}

// A key given outside the file is placed at the override that gave it.
TEST(ConfigYaml, OverridesArePlacedAtTheOverride) {
  const Doc d("rate: -2\nnoise: {sigma: [1, 2]}\n",
              {{"rate=-2", "rate"}, {"noise.sigma=[1, 2]", "noise.sigma"}});
  EXPECT_EQ(ErrorOf([&] { ReadNumber(d.Child("rate"), kPositive); }),
            "t.yaml: override 'rate=-2': key 'rate': value '-2' must be > 0");
  EXPECT_EQ(ErrorOf([&] { ReadNumber(d.Child("noise").Child("sigma"), kAnyFinite); }),
            "t.yaml: override 'noise.sigma=[1, 2]': key 'noise.sigma': value '[1, 2]': "
            "expected a number");
}

// Without a source, a message is the key's alone (a value read outside a file).
TEST(ConfigYaml, NoSourceNoPlace) {
  const YAML::Node node = YAML::Load("abc");
  const Document document("", node, {});
  const Field field(&document, node, "trials", YAML::Mark::null_mark(),
                    YAML::Mark::null_mark());
  EXPECT_EQ(ErrorOf([&] { ReadNumber(field, kAnyFinite); }),
            "key 'trials': value 'abc': expected a number");
}

TEST(ConfigYaml, MessagesOfAChoiceAndARange) {
  const std::string_view modes[] = {"aggregate", "raw"};
  EXPECT_EQ(ChoiceMessage("agregate", modes),
            "must be one of aggregate, raw; did you mean 'aggregate'?");
  EXPECT_EQ(ChoiceMessage("xyz", modes), "must be one of aggregate, raw");
  EXPECT_EQ(IntegerRangeText(1, 10), "must be an integer in [1, 10]");
  EXPECT_EQ(IntegerRangeText(0, std::numeric_limits<std::int64_t>::max()),
            "must be an integer >= 0");
}

TEST(ConfigYaml, EditDistance) {
  EXPECT_EQ(EditDistance("", ""), 0u);
  EXPECT_EQ(EditDistance("abc", "abc"), 0u);
  EXPECT_EQ(EditDistance("", "abc"), 3u);
  EXPECT_EQ(EditDistance("abc", ""), 3u);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(EditDistance("flaw", "lawn"), 2u);
  EXPECT_EQ(EditDistance("bias_mg", "bias_dps"), 3u);
  EXPECT_EQ(EditDistance("ab", "ba"), 2u);  // no transpositions: two substitutions
}

// "Close" is within a third of the name's length, at least 2 edits.
TEST(ConfigYaml, SuggestName) {
  const std::vector<std::string_view> modes = {"aggregate", "raw"};
  EXPECT_EQ(SuggestName("agregate", modes), "; did you mean 'aggregate'?");
  EXPECT_EQ(SuggestName("rwa", modes), "; did you mean 'raw'?");  // 2 edits
  EXPECT_EQ(SuggestName("xyz", modes), "; expected one of: aggregate, raw");
  const std::vector<std::string_view> noise = {"white_sigma_mg", "bias_instability_mg"};
  // A wrong unit suffix: 3 edits of a 15-character name (close = 5).
  EXPECT_EQ(SuggestName("white_sigma_dps", noise), "; did you mean 'white_sigma_mg'?");
  EXPECT_EQ(SuggestName("sigma", noise),
            "; expected one of: white_sigma_mg, bias_instability_mg");
  // Ties go to the first candidate.
  EXPECT_EQ(SuggestName("ab", std::vector<std::string_view>{"aa", "bb"}),
            "; did you mean 'aa'?");
}

}  // namespace
}  // namespace mpcal::experiments::config_yaml
