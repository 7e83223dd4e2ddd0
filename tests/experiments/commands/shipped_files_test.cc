// SPDX-License-Identifier: BSD-3-Clause
// The shipped studies and tables found by name (commands/shipped_files.h): the lookup
// on a folder of its own, and every command that takes a study, run as the binary
// from a folder that holds no study (its shipped files are the build tree's, laid out
// as an install's).
#include "experiments/commands/shipped_files.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "tests/experiments/commands/mpcal_binary.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

void Touch(const std::filesystem::path& path) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << "name: x\n";
}

class ShippedFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    Touch(dir_ / "share/configs/table1.yaml");
    Touch(dir_ / "share/configs/README.md");
    Touch(dir_ / "share/data/paper_table1.csv");
    Touch(dir_ / "mine.yaml");
    std::filesystem::create_directories(dir_ / "share/configs/folder.yaml");
  }
  std::filesystem::path shipped() const { return dir_ / "share"; }
  const TempDir dir_ = FreshTempDir("shipped_files");
};

TEST_F(ShippedFolder, FindsABareNameWithOrWithoutItsExtension) {
  for (const char* name : {"table1", "table1.yaml"}) {
    EXPECT_EQ(FindGivenOrShipped(name, ShippedKind::kStudy, shipped()),
              shipped() / "configs/table1.yaml")
        << name;
  }
  EXPECT_EQ(FindGivenOrShipped("paper_table1", ShippedKind::kTable, shipped()),
            shipped() / "data/paper_table1.csv");
}

TEST_F(ShippedFolder, AFileThatExistsIsTakenAsWritten) {
  const std::filesystem::path mine = dir_ / "mine.yaml";
  EXPECT_EQ(FindGivenOrShipped(mine.string(), ShippedKind::kStudy, shipped()), mine);
  const std::string dotted = (dir_ / "share/../mine.yaml").string();
  EXPECT_EQ(FindGivenOrShipped(dotted, ShippedKind::kStudy, shipped()), dotted);
}

TEST_F(ShippedFolder, RefusesWhatIsNotABareNameOfItsKind) {
  for (const char* name : {"./table1", "configs/table1.yaml", "README.md", "README",
                           "folder", "paper_table1", "", ".", ".."}) {
    EXPECT_EQ(FindGivenOrShipped(name, ShippedKind::kStudy, shipped()), std::nullopt)
        << name;
  }
  EXPECT_EQ(FindGivenOrShipped("table1", ShippedKind::kTable, shipped()), std::nullopt);
  EXPECT_EQ(FindGivenOrShipped("table1", ShippedKind::kStudy, {}), std::nullopt);
}

TEST_F(ShippedFolder, ListsEachKindsFolderAndNames) {
  const std::string listing = ListShipped(shipped());
  EXPECT_NE(listing.find("Shipped studies, in " + (shipped() / "configs").string()),
            std::string::npos)
      << listing;
  EXPECT_NE(listing.find("\n  table1\n"), std::string::npos) << listing;
  EXPECT_NE(listing.find("\n  paper_table1\n"), std::string::npos) << listing;
  EXPECT_EQ(listing.find("README"), std::string::npos) << listing;
  EXPECT_EQ(listing.find("folder"), std::string::npos) << listing;
  EXPECT_NE(ListShipped(dir_ / "nowhere").find("none (the folder is missing or empty"),
            std::string::npos);
}

// From a folder holding a folder named table1 (a study's name is not a file there),
// each command that takes a study reads the shipped one: the unknown key of --set is
// reported against the shipped file's path.
TEST(ShippedStudies, EveryCommandThatTakesAStudyFindsItByName) {
  const TempDir cwd = FreshTempDir("shipped_cwd");
  std::filesystem::create_directories(cwd / "table1");
  const std::vector<std::vector<std::string>> commands = {
      {"run", "table1", "--out", "o"},
      {"crlb", "table1.yaml"},
      {"fit-table", "table1", "--table", "paper_table1"},
      {"order", "drift"},
      {"plan", "table1", "--target", "accelerometer.bias<=1mg"},
      {"simulate-log", "log_imu", "--out", "log.csv"},
      {"allan", "drift", "--out", "o"},
  };
  for (std::vector<std::string> args : commands) {
    const std::string study = args[1].ends_with(".yaml") ? args[1] : args[1] + ".yaml";
    args.insert(args.end(), {"--set", "no_such_key=1"});
    const MpcalOutcome o = RunMpcalBinary(args, cwd);
    EXPECT_EQ(o.status, 2) << args[0] << ": " << o.error;
    EXPECT_NE(o.error.find("share/mpcal/configs/" + study + ": override 'no_such_key=1'"),
              std::string::npos)
        << args[0] << ": " << o.error;
  }
  EXPECT_FALSE(std::filesystem::exists(cwd / "o"));
}

TEST(ShippedStudies, AnUnknownNameSaysWhereToSeeTheNames) {
  const TempDir cwd = FreshTempDir("shipped_unknown");
  std::filesystem::create_directories(cwd);
  MpcalOutcome o = RunMpcalBinary({"crlb", "no_such_study"}, cwd);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.error.find("File does not exist: no_such_study, nor is it the name of one "
                         "of the shipped studies (mpcal --list-studies names them)"),
            std::string::npos)
      << o.error;
  o = RunMpcalBinary({"fit-table", "table1", "--table", "paper_table9"}, cwd);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.error.find("--table: File does not exist: paper_table9, nor is it the name "
                         "of one of the shipped tables"),
            std::string::npos)
      << o.error;
  o = RunMpcalBinary({"crlb", "./table1"}, cwd);  // a path, not a name
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.error.find("File does not exist: ./table1\n"), std::string::npos)
      << o.error;
}

TEST(ShippedStudies, ListStudiesNamesEveryShippedStudy) {
  const TempDir out = FreshTempDir("shipped_list");
  std::filesystem::create_directories(out);
  const std::filesystem::path listing = out / "listing.txt";
  // RunMpcalBinary discards standard output: the listing goes to a file by the shell.
  const std::string command =
      std::string("'") + MPCAL_BINARY + "' --list-studies > '" + listing.string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const std::string text = ReadFile(listing);
  int studies = 0;
  for (const auto& entry : std::filesystem::directory_iterator(
           std::filesystem::path(MPCAL_SOURCE_DIR) / "experiments/configs")) {
    if (entry.path().extension() != ".yaml") continue;
    ++studies;
    EXPECT_NE(text.find("\n  " + entry.path().stem().string() + "\n"), std::string::npos)
        << entry.path() << " not in:\n"
        << text;
  }
  EXPECT_GE(studies, 10);
  EXPECT_NE(text.find("share/mpcal/configs (a name stands for its file"),
            std::string::npos)
      << text;
}

}  // namespace
}  // namespace mpcal::experiments::testing
