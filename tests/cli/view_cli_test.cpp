// `explora view` as a user runs it: the page, its size line, and the errors that name what is wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/shell.h"
#include "render/tiny_trial.h"

namespace {

namespace fs = std::filesystem;
using explora::testing::run_shell;
using namespace explora::render::test_support;

const std::string kExplora = EXPLORA_BINARY;

class ViewCli : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_);
    write_tiny_trial(db_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  const fs::path dir_ = temp_path("view_cli");
  const std::string db_ = (dir_ / "t.db").string();
};

TEST_F(ViewCli, WritesOnePage) {
  const auto out = run_shell(kExplora + " view " + db_ + " --trial " + kTinyTrialId + " -o " + (dir_ / "page").string());
  ASSERT_EQ(out.status, 0) << out.text;
  EXPECT_NE(out.text.find("page/index.html"), std::string::npos) << out.text;
  EXPECT_NE(out.text.find("10 of 10 recorded steps"), std::string::npos) << out.text;
  EXPECT_GT(fs::file_size(dir_ / "page" / "index.html"), 10000u);
  EXPECT_EQ(fs::directory_iterator(dir_ / "page")->path().filename(), "index.html");  // nothing else beside it

  const auto every = run_shell(kExplora + " view " + db_ + " --trial " + kTinyTrialId + " --every 4 -o " + (dir_ / "p4").string());
  ASSERT_EQ(every.status, 0) << every.text;
  EXPECT_NE(every.text.find("4 of 10 recorded steps"), std::string::npos) << every.text;
}

TEST_F(ViewCli, BadInputExitsWithTwoAndSaysWhat) {
  auto out = run_shell(kExplora + " view " + db_ + " --trial 0123456789abcdef -o " + (dir_ / "x").string());
  EXPECT_EQ(out.status, 2) << out.text;
  EXPECT_NE(out.text.find("0123456789abcdef"), std::string::npos) << out.text;
  EXPECT_NE(out.text.find("no such trial"), std::string::npos) << out.text;
  EXPECT_FALSE(fs::exists(dir_ / "x"));

  const fs::path bogus = dir_ / "notes.db";
  std::ofstream(bogus) << "this is not a database";
  out = run_shell(kExplora + " view " + bogus.string() + " --trial " + kTinyTrialId + " -o " + (dir_ / "x").string());
  EXPECT_EQ(out.status, 2) << out.text;
  EXPECT_NE(out.text.find("notes.db"), std::string::npos) << out.text;

  out = run_shell(kExplora + " view " + db_ + " --trial " + kTinyTrialId + " --every 0 -o " + (dir_ / "x").string());
  EXPECT_EQ(out.status, 2) << out.text;
  EXPECT_NE(out.text.find("--every"), std::string::npos) << out.text;
  out = run_shell(kExplora + " view " + db_ + " --trial " + kTinyTrialId + " --style neon -o " + (dir_ / "x").string());
  EXPECT_EQ(out.status, 2) << out.text;
  EXPECT_NE(out.text.find("neon"), std::string::npos) << out.text;
}

}  // namespace
