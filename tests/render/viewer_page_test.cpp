// The viewer page's data (viewer_data.h) and the page around it (viewer_page.h), on the tiny
// trial; the page itself is driven in Chromium by tests/viewer/viewer_browser_test.mjs.
#include "explora/render/viewer_page.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "explora/error.h"
#include "explora/frontier.h"
#include "support/raw_sql.h"
#include "tiny_trial.h"

namespace explora::render {
namespace {

using namespace test_support;
using nlohmann::json;

class ViewerPageTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    db_ = new std::string(temp_path("viewer.db"));
    write_tiny_trial(*db_);
    // what a back end gets wrong: a second estimate of landmark 2 and one of no known landmark,
    // and an event whose text would end the page's script element early
    const std::string id = kTinyTrialId;
    ASSERT_EQ(explora::testing::execute_sql(*db_,
                  "INSERT INTO landmarks VALUES ('" + id + "', 100, 2, 4.5, 1.2, 1, 0.01, 0, 0, 0.01, 0, 0.01);"
                  "INSERT INTO landmarks VALUES ('" + id + "', 101, -1, 3, 3, 1, 0.01, 0, 0, 0.01, 0, 0.01);"
                  "INSERT INTO events VALUES ('" + id + "', 100, 5, 0, 'NOTE', '{\"text\": \"</script><b>bold\"}');"),
              SQLITE_OK);
  }
  static void TearDownTestSuite() {
    remove_db(*db_);
    delete db_;
  }
  void SetUp() override {
    store_ = Store::open(*db_, OpenMode::kReadOnly);
    trial_ = TrialFrames::load(*store_, kTinyTrialId);
  }
  json data(int every = 1) const {
    ViewerDataOptions o;
    o.every = every;
    return viewer_data(*trial_, default_style(), store_->team_steps(kTinyTrialId), store_->events(kTinyTrialId), o);
  }
  static std::string* db_;
  std::unique_ptr<Store> store_;
  std::unique_ptr<TrialFrames> trial_;
};
std::string* ViewerPageTest::db_ = nullptr;

TEST_F(ViewerPageTest, HoldsEveryStepAsRecorded) {
  const json d = data();
  EXPECT_EQ(d["format"], "explora-viewer");
  EXPECT_EQ(d["version"], kViewerFormatVersion);
  EXPECT_EQ(d["trial"]["id"], kTinyTrialId);
  EXPECT_EQ(d["trial"]["seed"], "1");
  EXPECT_EQ(d["steps"]["recorded"], 10);
  EXPECT_EQ(d["steps"]["kept"], 10);
  EXPECT_EQ(d["steps"]["every"], 1);
  ASSERT_EQ(d["robots"].size(), 1u);
  const json& r = d["robots"][0];
  const auto rows = store_->robot_steps(kTinyTrialId);
  ASSERT_EQ(r["tx"].size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(d["steps"]["step"][i], rows[i].step);
    const RobotStepRecord& rec = rows[i].record;
    // rounded to 1e-4, not more
    EXPECT_NEAR(r["tx"][i].get<double>(), rec.true_pose.x, 0.5e-4 + 1e-12);
    EXPECT_NEAR(r["ty"][i].get<double>(), rec.true_pose.y, 0.5e-4 + 1e-12);
    EXPECT_NEAR(r["tt"][i].get<double>(), rec.true_pose.theta, 0.5e-4 + 1e-12);
    EXPECT_NEAR(r["ex"][i].get<double>(), rec.estimated_pose.x, 0.5e-4 + 1e-12);
    EXPECT_NEAR(r["et"][i].get<double>(), rec.estimated_pose.theta, 0.5e-4 + 1e-12);
    EXPECT_NEAR(r["cxx"][i].get<double>(), rec.pose_covariance(0, 0), 1e-3 * rec.pose_covariance(0, 0));
    EXPECT_NEAR(r["cxy"][i].get<double>(), rec.pose_covariance(0, 1), 1e-3 * rec.pose_covariance(0, 1) + 1e-15);
    EXPECT_EQ(r["gx"][i], 5.0);
    EXPECT_EQ(r["plan"][i], 0);
    EXPECT_EQ(d["behaviours"][r["behaviour"][i].get<int>()], "frontier");
  }
  ASSERT_EQ(d["plans"][0].size(), 1u);
  EXPECT_EQ(d["plans"][0][0]["path"].size(), 8u);  // four points, x and y
  EXPECT_EQ(d["metrics"]["map_error_rms_m"], 0.094);
}

TEST_F(ViewerPageTest, GridRunsAndFrontiersDecodeToTheSnapshots) {
  const json d = data();
  const auto grids = store_->grids(kTinyTrialId);
  ASSERT_EQ(d["grids"].size(), grids.size());
  ASSERT_EQ(grids.size(), 2u);
  for (std::size_t g = 0; g < grids.size(); ++g) {
    const json& jg = d["grids"][g];
    EXPECT_EQ(jg["step"], grids[g].step);
    EXPECT_EQ(jg["width"], grids[g].geometry.width);
    std::vector<std::uint8_t> cells;
    for (const auto& run : jg["runs"]) cells.insert(cells.end(), run.get<std::int64_t>() / 3, run.get<std::int64_t>() % 3);
    EXPECT_EQ(cells, grids[g].states);
    std::vector<int> frontier;
    int at = 0;
    for (const auto& delta : jg["frontier"]) frontier.push_back(at += delta.get<int>());
    EXPECT_EQ(frontier, find_frontier_cells(grids[g].geometry, grids[g].states));
    EXPECT_FALSE(frontier.empty());
  }
  // each step names the latest snapshot at or before it
  EXPECT_EQ(d["steps"]["grid"][0], 0);
  EXPECT_EQ(d["steps"]["grid"][8], 0);
  EXPECT_EQ(d["steps"]["grid"][9], 1);
}

TEST_F(ViewerPageTest, MarksAssociationErrors) {
  const json d = data();
  std::map<int, json> by_id;
  for (const json& m : d["landmark_estimates"]) by_id[m["id"].get<int>()] = m;
  ASSERT_EQ(by_id.size(), 7u);
  EXPECT_EQ(by_id[2]["association"], nullptr);        // the first estimate of landmark 2
  EXPECT_EQ(by_id[100]["association"], "duplicate");  // the second
  EXPECT_EQ(by_id[101]["association"], "unknown");
  EXPECT_NEAR(by_id[0]["error_m"].get<double>(), std::hypot(0.08, 0.05), 1e-4);
}

TEST_F(ViewerPageTest, DecimatesOnlyWhenAskedAndSaysSo) {
  const json d = data(4);
  EXPECT_EQ(d["steps"]["every"], 4);
  EXPECT_EQ(d["steps"]["recorded"], 10);
  EXPECT_EQ(d["steps"]["step"], json({0, 4, 8, 9}));  // the last one kept too
  EXPECT_EQ(d["robots"][0]["tx"].size(), 4u);
  EXPECT_EQ(data(3)["steps"]["step"], json({0, 3, 6, 9}));
  EXPECT_THROW(data(0), InputError);
}

TEST_F(ViewerPageTest, PageInlinesEverythingAndKeepsTheScriptWhole) {
  const std::string page = viewer_html(data());
  EXPECT_EQ(page.find("http://"), std::string::npos);
  EXPECT_EQ(page.find("https://"), std::string::npos);
  EXPECT_EQ(page.find("EXPLORA_VIEWER_"), std::string::npos);  // every placeholder filled
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  // exactly the two script elements close: the event's "</script>" is escaped
  std::size_t closes = 0;
  for (std::size_t at = page.find("</script>"); at != std::string::npos; at = page.find("</script>", at + 1)) ++closes;
  EXPECT_EQ(closes, 2u);
  const std::string open = "<script type=\"application/json\" id=\"explora-data\">";
  const std::size_t begin = page.find(open) + open.size(), end = page.find("</script>", begin);
  const json back = json::parse(page.substr(begin, end - begin));
  EXPECT_EQ(back, json::parse(data().dump()));  // NaN is written as null
  bool found = false;
  for (const json& e : back["events"]) found |= e[2] == "NOTE" && e[3]["text"] == "</script><b>bold";
  EXPECT_TRUE(found);
}

TEST_F(ViewerPageTest, WritesTheFileAndRefusesAnUnknownTrial) {
  const std::string dir = temp_path("viewer_page");
  const ViewerPageInfo info = write_viewer_page(*store_, kTinyTrialId, dir);
  EXPECT_EQ(info.path, dir + "/index.html");
  EXPECT_EQ(info.steps_kept, 10);
  std::ifstream in(info.path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.size(), info.bytes);
  EXPECT_NE(text.find("tiny · nearest-frontier · trial 00000000000071a7"), std::string::npos);
  std::filesystem::remove_all(dir);
  try {
    write_viewer_page(*store_, "feedfacefeedface", dir);
    FAIL() << "an unknown trial was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("feedfacefeedface"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(*db_), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir));
}

}  // namespace
}  // namespace explora::render
