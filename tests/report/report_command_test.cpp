// `explora report` as a user runs it: real trials recorded by `explora run`, then the report.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/files.h"
#include "support/shell.h"

namespace {

using explora::testing::shell;
using explora::testing::TempDir;

namespace fs = std::filesystem;

const std::string kExplora = EXPLORA_BINARY;

TEST(ReportCommand, WritesHtmlPdfAndJson) {
  const TempDir dir("explora_report_cli");
  const std::string db = (dir.path / "c.db").string();
  for (int seed : {1, 2}) {
    std::string out;
    ASSERT_EQ(shell(kExplora + " run small --planner nearest-frontier --robots 1 --seed " + std::to_string(seed) + " --db " + db + " --json", &out), 0) << out;
  }
  const fs::path out_dir = dir.path / "report";
  std::string out;
  ASSERT_EQ(shell(kExplora + " report " + db + " -o " + out_dir.string() + " --title 'CLI <check>' --no-video", &out), 0) << out;
  EXPECT_NE(out.find("index.html"), std::string::npos) << out;
  for (const char* f : {"index.html", "report.pdf", "report.json"}) {
    ASSERT_TRUE(fs::exists(out_dir / f)) << f;
    EXPECT_GT(fs::file_size(out_dir / f), 1000u) << f;
  }
  std::ifstream in(out_dir / "report.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["title"], "CLI <check>");
  EXPECT_EQ(j["trials"], 2);
  EXPECT_EQ(j["groups"].size(), 1u);
  EXPECT_EQ(j["video"]["file"], "");  // --no-video
  EXPECT_EQ(j["baseline"], nullptr);
}

TEST(ReportCommand, LinksAViewerPagePerRepresentativeTrialUnlessToldNot) {
  const TempDir dir("explora_report_cli");
  const std::string db = (dir.path / "v.db").string();
  for (const char* planner : {"nearest-frontier", "reactive"}) {
    std::string out;
    ASSERT_EQ(shell(kExplora + " run small --planner " + planner + " --robots 1 --db " + db + " --json", &out), 0) << out;
  }
  const fs::path with = dir.path / "with", without = dir.path / "without";
  std::string out;
  ASSERT_EQ(shell(kExplora + " report " + db + " -o " + with.string() + " --no-video", &out), 0) << out;
  EXPECT_NE(out.find("2 viewer pages"), std::string::npos) << out;
  std::ifstream in(with / "report.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["pictures"].size(), 2u);
  std::ifstream html_in(with / "index.html");
  const std::string html((std::istreambuf_iterator<char>(html_in)), std::istreambuf_iterator<char>());
  for (const auto& p : j["pictures"]) {
    const std::string page = p["viewer"];
    EXPECT_EQ(page, "viewer/" + p["trial_id"].get<std::string>() + "/index.html");
    ASSERT_TRUE(fs::exists(with / page)) << page;
    EXPECT_GT(fs::file_size(with / page), 10000u);
    EXPECT_NE(html.find("href=\"" + page + "\""), std::string::npos) << page;
  }
  ASSERT_EQ(shell(kExplora + " report " + db + " -o " + without.string() + " --no-video --no-viewer", &out), 0) << out;
  EXPECT_FALSE(fs::exists(without / "viewer"));
  std::ifstream html2(without / "index.html");
  const std::string plain((std::istreambuf_iterator<char>(html2)), std::istreambuf_iterator<char>());
  EXPECT_EQ(plain.find("viewer/"), std::string::npos);
  EXPECT_TRUE(fs::exists(without / "pictures"));  // the thumbnails stay
}

TEST(ReportCommand, BadInputExitsWithTwoNamingTheFile) {
  const TempDir dir("explora_report_cli");
  const fs::path bogus = dir.path / "notes.db";
  { std::ofstream(bogus) << "this is not a database"; }
  std::string out;
  EXPECT_EQ(shell(kExplora + " report " + bogus.string() + " -o " + (dir.path / "r").string(), &out), 2) << out;
  EXPECT_NE(out.find("notes.db"), std::string::npos) << out;
  EXPECT_EQ(shell(kExplora + " report " + (dir.path / "missing.db").string() + " -o " + (dir.path / "r").string(), &out), 2) << out;
  EXPECT_FALSE(fs::exists(dir.path / "r" / "index.html"));
}

}  // namespace
