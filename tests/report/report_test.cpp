// The whole report over real recorded trials: its numbers against SQL aggregates over the same
// file, the HTML in headless Chromium, the PDF through pdftotext, several databases, a baseline.
#include "explora/report/report.h"

#include <cairo.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "explora/render/video.h"
#include "explora/store.h"
#include "support/raw_sql.h"
#include "support/files.h"
#include "support/shell.h"

namespace explora::report {
namespace {

using testing::read_file;
using testing::shell;

namespace fs = std::filesystem;

const std::vector<std::string> kPlanners = {"nearest-frontier", "market"};
const std::vector<int> kTeams = {1, 2};
const std::vector<int> kSeeds = {1, 2, 3};

std::string strip_spaces(const std::string& s) {
  std::string out;
  for (char c : s)
    if (!std::isspace(static_cast<unsigned char>(c))) out += c;
  return out;
}

// a failed trial in the (small, none, nearest-frontier, 1) group, written through the recorder
void record_failed(const std::string& db) {
  auto store = Store::open(db, OpenMode::kReadWrite);
  TrialInfo info;
  info.trial_id = "f000000000000001";
  info.scenario_name = "small";
  info.scenario_hash = "0000000000000000";
  info.planner = "nearest-frontier";
  info.slam = "none";
  info.robots = 1;
  info.seed = 99;
  info.config_json = "{}";
  info.code_version = store->trials().front().code_version;  // as if the build that ran the others had
  info.start_poses.assign(1, Pose2{});
  auto rec = store->make_recorder();
  rec->begin(info);
  TrialResult r;
  r.status = "failed";
  r.termination = "error";
  r.reason = "pose became NaN <injected>";
  rec->finish(r);
}

// synthetic baseline: one group much slower than today
void record_slow_baseline(const std::string& db) {
  auto store = Store::open(db, OpenMode::kReadWrite);
  for (int i = 0; i < 3; ++i) {
    TrialInfo info;
    info.trial_id = "e00000000000000" + std::to_string(i);
    info.scenario_name = "small";
    info.scenario_hash = "0000000000000000";
    info.planner = "nearest-frontier";
    info.slam = "none";
    info.robots = 1;
    info.seed = static_cast<std::uint64_t>(i);
    info.config_json = "{}";
    info.start_poses.assign(1, Pose2{});
    auto rec = store->make_recorder();
    rec->begin(info);
    TrialResult r;
    r.status = "finished";
    r.termination = "done";
    r.metrics.exploration_time_s = 10000 + 100 * i;
    r.metrics.explored_fraction = 0.99;
    rec->finish(r);
  }
}

class ReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("explora_report_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    db_ = (root_ / "campaign.db").string();
    for (const std::string& planner : kPlanners)
      for (int robots : kTeams)
        for (int seed : kSeeds) {
          const std::string cmd = std::string(EXPLORA_BINARY) + " run small --planner " + planner + " --robots " +
                                  std::to_string(robots) + " --seed " + std::to_string(seed) + " --db " + db_ + " --json";
          std::string out;
          ASSERT_EQ(shell(cmd, &out), 0) << cmd << "\n" << out;
        }
    record_failed(db_);
    ReportOptions options;
    options.title = "Nightly <campaign> & \"friends\"";
    options.databases = {db_};
    report_ = new Report(build_report(options));
    dir_ = root_ / "out";
    write_report(*report_, dir_.string());
    json_ = nlohmann::json::parse(read_file(dir_ / "report.json"));
  }
  static void TearDownTestSuite() {
    delete report_;
    report_ = nullptr;
    fs::remove_all(root_);
  }

  static fs::path root_, dir_;
  static std::string db_;
  static Report* report_;
  static nlohmann::json json_;
};
fs::path ReportTest::root_, ReportTest::dir_;
std::string ReportTest::db_;
Report* ReportTest::report_ = nullptr;
nlohmann::json ReportTest::json_;

class Sql {
 public:
  explicit Sql(const std::string& path) { EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK); }
  ~Sql() { sqlite3_close(db_); }
  // rows of doubles (NaN for NULL) of a query with the group's four parameters bound
  std::vector<std::vector<double>> query(const std::string& sql, const nlohmann::json& g) {
    sqlite3_stmt* s = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(db_) << "\n" << sql;
    const std::string scenario = g["scenario"], slam = g["slam"], planner = g["planner"];
    sqlite3_bind_text(s, 1, scenario.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(s, 2, slam.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(s, 3, planner.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_int(s, 4, g["robots"].get<int>());
    std::vector<std::vector<double>> rows;
    while (sqlite3_step(s) == SQLITE_ROW) {
      std::vector<double> row;
      for (int c = 0; c < sqlite3_column_count(s); ++c)
        row.push_back(sqlite3_column_type(s, c) == SQLITE_NULL ? NAN : sqlite3_column_double(s, c));
      rows.push_back(row);
    }
    sqlite3_finalize(s);
    return rows;
  }

 private:
  sqlite3* db_ = nullptr;
};

constexpr const char* kGroup = "scenario_name = ?1 AND slam = ?2 AND planner = ?3 AND robots = ?4";

// count and mean over the finished trials of the first time a team step reaches the threshold
std::string fmt_threshold(double threshold) {
  return "SELECT COUNT(t), AVG(t) FROM (SELECT (SELECT MIN(time) FROM team_steps s WHERE s.trial_id = trials.trial_id AND "
         "s.explored_fraction >= " + std::to_string(threshold) + ") AS t FROM trials WHERE status = 'finished' AND " + kGroup + ")";
}

double json_number(const nlohmann::json& j) { return j.is_null() ? NAN : j.get<double>(); }

void expect_same(double report, double sql, const std::string& what) {
  if (std::isnan(sql)) {
    EXPECT_TRUE(std::isnan(report)) << what << ": report " << report << ", SQL NULL";
    return;
  }
  EXPECT_NEAR(report, sql, 1e-9 * std::max(1.0, std::fabs(sql))) << what;
}

TEST_F(ReportTest, GroupNumbersEqualSqlAggregates) {
  Sql sql(db_);
  const std::map<int, double> t975 = {{1, 12.706205}, {2, 4.302653}, {3, 3.182446}, {4, 2.776445}, {5, 2.570582}};
  ASSERT_EQ(json_["groups"].size(), kPlanners.size() * kTeams.size());
  int trials = 0;
  for (const auto& g : json_["groups"]) {
    const std::string label = g.dump().substr(0, 90);
    const auto counts = sql.query(std::string("SELECT COUNT(*), SUM(status = 'failed'), SUM(status = 'finished' AND termination = 'done') "
                                              "FROM trials WHERE status IN ('finished', 'failed') AND ") + kGroup, g)[0];
    EXPECT_EQ(g["trials"].get<double>(), counts[0]) << label;
    EXPECT_EQ(g["failed"].get<double>(), counts[1]) << label;
    EXPECT_EQ(g["completed"].get<double>(), counts[2]) << label;
    expect_same(g["completion_rate"], counts[2] / counts[0], label + " completion");
    trials += static_cast<int>(counts[0]);
    for (const char* metric : {"exploration_time_s", "explored_fraction", "occupancy_accuracy", "path_length_m", "collisions",
                               "map_error_rms_m", "map_error_mrxt", "ate_rms_m"}) {
      const std::string v = std::string("json_extract(metrics_json, '$.") + metric + "')";
      const auto agg = sql.query("SELECT COUNT(" + v + "), AVG(" + v + "), SUM(" + v + " * " + v + "), SUM(" + v + "), MIN(" + v +
                                     "), MAX(" + v + ") FROM trials WHERE status = 'finished' AND " + kGroup,
                                 g)[0];
      const auto& m = g["metrics"][metric];
      const std::string what = label + " " + metric;
      EXPECT_EQ(m["n"].get<double>(), agg[0]) << what;
      expect_same(json_number(m["mean"]), agg[1], what + " mean");
      expect_same(json_number(m["min"]), agg[4], what + " min");
      expect_same(json_number(m["max"]), agg[5], what + " max");
      const double n = agg[0];
      if (n >= 2) {
        const double sd = std::sqrt(std::max(0.0, (agg[2] - agg[3] * agg[3] / n) / (n - 1)));
        EXPECT_NEAR(json_number(m["std"]), sd, 1e-6 * std::max(1.0, sd)) << what << " std";
      }
      if (n >= 3) {
        // the t interval cut to the metric's range: none is negative, fractions stay under 1
        const double sd = std::sqrt(std::max(0.0, (agg[2] - agg[3] * agg[3] / n) / (n - 1)));
        const double half = t975.at(static_cast<int>(n) - 1) * sd / std::sqrt(n);
        const bool fraction = std::string(metric) == "explored_fraction" || std::string(metric) == "occupancy_accuracy";
        const double low = std::max(0.0, agg[1] - half), high = fraction ? std::min(1.0, agg[1] + half) : agg[1] + half;
        EXPECT_NEAR(json_number(m["ci_low"]), low, 1e-5 * std::max(1.0, std::fabs(agg[1]))) << what;
        EXPECT_NEAR(json_number(m["ci_high"]), high, 1e-5 * std::max(1.0, std::fabs(agg[1]))) << what;
      } else {
        EXPECT_TRUE(m["ci_low"].is_null() && m["ci_high"].is_null()) << what << ": no interval below 3 trials";
      }
      // median from the sorted values SQL returns
      const auto sorted = sql.query("SELECT " + v + " AS x FROM trials WHERE status = 'finished' AND x IS NOT NULL AND " + kGroup +
                                        " ORDER BY x",
                                    g);
      if (!sorted.empty()) {
        const std::size_t k = sorted.size();
        const double median = k % 2 ? sorted[k / 2][0] : 0.5 * (sorted[k / 2 - 1][0] + sorted[k / 2][0]);
        expect_same(json_number(m["median"]), median, what + " median");
      } else {
        EXPECT_TRUE(m["median"].is_null()) << what;  // slam none: map errors absent, not zero
      }
    }
    // time to 90% / 99% explored: first team step at or above the threshold, per finished trial
    for (const auto& [key, threshold] : {std::pair{"time_to_90_s", 0.9}, std::pair{"time_to_99_s", 0.99}}) {
      const auto agg = sql.query(fmt_threshold(threshold), g)[0];
      expect_same(json_number(g["metrics"][key]["mean"]), agg[1], label + " " + key);
      EXPECT_EQ(g["metrics"][key]["n"].get<double>(), agg[0]) << label << key;
    }
  }
  EXPECT_EQ(trials, static_cast<int>(kPlanners.size() * kTeams.size() * kSeeds.size()) + 1);
}

TEST_F(ReportTest, ComparisonsUseTheGroupMeansAndHolm) {
  ASSERT_FALSE(json_["comparisons"].empty());
  std::map<std::tuple<std::string, int>, double> mean_time;
  for (const auto& g : json_["groups"])
    mean_time[{g["planner"].get<std::string>(), g["robots"].get<int>()}] = json_number(g["metrics"]["exploration_time_s"]["mean"]);
  const std::string html = read_file(dir_ / "index.html");
  for (const auto& c : json_["comparisons"]) {
    EXPECT_GE(c["p_holm"].get<double>(), c["p"].get<double>());
    EXPECT_LE(c["p_holm"].get<double>(), 1.0);
    if (c["metric"] == "exploration_time_s") {
      const double mean_a = mean_time[{c["a"].get<std::string>(), c["robots"].get<int>()}];
      const double mean_b = mean_time[{c["b"].get<std::string>(), c["robots"].get<int>()}];
      EXPECT_DOUBLE_EQ(c["mean_a"].get<double>(), mean_a);
      EXPECT_DOUBLE_EQ(c["mean_b"].get<double>(), mean_b);
      EXPECT_LE(c["mean_a"].get<double>(), c["mean_b"].get<double>());
    }
    const std::string sentence = c["sentence"];
    // clear differences are stated in full; the others are counted (and listed in the tests table)
    if (c["significant"].get<bool>()) {
      EXPECT_NE(html.find(sentence.substr(0, sentence.find(':'))), std::string::npos) << sentence;
    }
    EXPECT_TRUE(std::regex_search(sentence, std::regex(R"(with \d robots?: [0-9.]+ s vs [0-9.]+ s, p [=<] [0-9.]+$)"))) << sentence;
  }
  // one ranking row per strategy, positions starting at 1
  ASSERT_EQ(json_["ranking"].size(), kPlanners.size());
  EXPECT_EQ(json_["ranking"][0]["position"], 1);
}

TEST_F(ReportTest, HtmlIsOfflineEscapedAndItsAssetsExist) {
  const std::string html = read_file(dir_ / "index.html");
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_NE(html.find("Nightly &lt;campaign&gt; &amp; &quot;friends&quot;"), std::string::npos);
  EXPECT_EQ(html.find("<campaign>"), std::string::npos);
  EXPECT_NE(html.find("pose became NaN &lt;injected&gt;"), std::string::npos);  // the failed trial's reason
  // every trial was recorded by one build (the explora command's), and the header says so
  ASSERT_EQ(json_["code_versions"].size(), 1u);
  const std::string build = json_["code_versions"].begin().key();
  EXPECT_TRUE(std::regex_match(build, std::regex(R"(\d+\.\d+\.\d+(\+g[0-9a-f]{12}(\.dirty)?)?)"))) << build;
  EXPECT_EQ(json_["code_versions"][build], json_["trials"]);
  EXPECT_NE(html.find("Recorded by explora " + build + " (" + json_["trials"].dump() + " trials)."), std::string::npos);
  std::set<std::string> sources;
  const std::regex src(R"re(<(img|video)[^>]* src="([^"]+)")re");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), src); it != std::sregex_iterator(); ++it) sources.insert((*it)[2]);
  std::size_t thumbnails = 0;
  for (const Picture& p : report_->pictures) thumbnails += !p.thumbnail.empty();
  EXPECT_EQ(thumbnails, kPlanners.size());  // one representative per strategy, all real trials
  const std::size_t videos = report_->video.path.empty() ? 0 : 1;
  if (!render::find_program("ffmpeg").empty()) {
    EXPECT_EQ(videos, 1u) << report_->video.note;
  }
  EXPECT_EQ(sources.size(), report_->figures.size() + thumbnails + videos);
  for (const std::string& s : sources) {
    EXPECT_FALSE(s.starts_with("/") || s.starts_with("http")) << s << " must be relative (offline)";
    ASSERT_TRUE(fs::exists(dir_ / s)) << s;
    EXPECT_GT(fs::file_size(dir_ / s), 500u) << s;
  }
  // the figures: for each scenario/slam, time bars, box plot, Pareto scatter, one band per team size
  EXPECT_EQ(report_->figures.size(), 3 + kTeams.size());
}

std::string find_chromium() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
    const std::string p = render::find_program(name);
    if (!p.empty()) return p;
  }
  return "";
}

// fraction of pixels that differ from the top-left one, and distinct colours
std::pair<double, std::size_t> ink(const fs::path& png) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS) << png;
  const int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  std::set<std::uint32_t> colours;
  long differ = 0;
  const std::uint32_t bg = data ? *reinterpret_cast<const std::uint32_t*>(data) : 0;
  for (int y = 0; y < h && data; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint32_t px = reinterpret_cast<const std::uint32_t*>(data + y * stride)[x];
      colours.insert(px);
      differ += px != bg;
    }
  cairo_surface_destroy(s);
  const long pixels = static_cast<long>(w) * h;
  return {pixels > 0 ? static_cast<double>(differ) / static_cast<double>(pixels) : 0.0, colours.size()};
}

TEST_F(ReportTest, OpensInHeadlessChromium) {
  const std::string chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium not found on PATH (apt-get install chromium; tools/install-deps.sh)";
  const std::string flags = " --headless=new --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir=" +
                            (root_ / "chromium-profile").string() + " --run-all-compositor-stages-before-draw --virtual-time-budget=5000 ";
  const std::string url = "file://" + fs::absolute(dir_ / "index.html").string();
  std::string dom;
  ASSERT_EQ(shell("timeout 120 " + chromium + flags + "--dump-dom " + url, &dom), 0) << dom;
  // the DOM after load holds every chart and thumbnail element
  for (const Figure& f : report_->figures) EXPECT_NE(dom.find("src=\"charts/" + f.id + ".svg\""), std::string::npos) << f.id;
  for (const Picture& p : report_->pictures)
    if (!p.thumbnail.empty()) {
      EXPECT_NE(dom.find("src=\"" + p.thumbnail + "\""), std::string::npos) << p.thumbnail;
    }
  EXPECT_NE(dom.find("Nightly &lt;campaign&gt;"), std::string::npos);

  const fs::path shot = root_ / "page.png";
  std::string out;
  ASSERT_EQ(shell("timeout 120 " + chromium + flags + "--window-size=1280,2000 --screenshot=" + shot.string() + " " + url, &out), 0) << out;
  ASSERT_TRUE(fs::exists(shot)) << out;
  const auto [page_ink, page_colours] = ink(shot);
  EXPECT_GT(page_ink, 0.02) << "screenshot of the page is blank";
  EXPECT_GT(page_colours, 16u);
  // a chart alone: Chromium draws the SVG (bars, axes, text), not a broken-image icon
  const fs::path chart_shot = root_ / "chart.png";
  const std::string chart_url = "file://" + fs::absolute(dir_ / ("charts/" + report_->figures[0].id + ".svg")).string();
  ASSERT_EQ(shell("timeout 120 " + chromium + flags + "--window-size=900,480 --screenshot=" + chart_shot.string() + " " + chart_url, &out), 0) << out;
  const auto [chart_ink, chart_colours] = ink(chart_shot);
  EXPECT_GT(chart_ink, 0.03) << "chart screenshot is blank";
  EXPECT_GT(chart_colours, 8u);
}

TEST_F(ReportTest, PdfHasTheExpectedPagesAndText) {
  if (render::find_program("pdftotext").empty()) GTEST_SKIP() << "pdftotext not found (apt-get install poppler-utils)";
  const fs::path txt = root_ / "report.txt";
  std::string out;
  ASSERT_EQ(shell("pdftotext " + (dir_ / "report.pdf").string() + " " + txt.string(), &out), 0) << out;
  const std::string text = read_file(txt);
  std::vector<std::string> pages;
  std::size_t start = 0;
  for (std::size_t ff = text.find('\f'); ff != std::string::npos; ff = text.find('\f', start)) {
    pages.push_back(text.substr(start, ff - start));
    start = ff + 1;
  }
  const auto& titles = json_["pdf_pages"];
  ASSERT_EQ(pages.size(), titles.size());
  // title page, ranking, two aggregate tables, one page per chart, pictures, tests, failed, method
  EXPECT_GE(pages.size(), 4 + report_->figures.size() + 4);
  for (std::size_t i = 0; i < pages.size(); ++i)
    EXPECT_NE(strip_spaces(pages[i]).find(strip_spaces(titles[i].get<std::string>())), std::string::npos)
        << "page " << i + 1 << " lacks its title " << titles[i];
  EXPECT_NE(strip_spaces(pages[0]).find(strip_spaces("Nightly <campaign> & \"friends\"")), std::string::npos);
  const std::string all = strip_spaces(text);
  int unclear = 0;
  for (const auto& c : json_["comparisons"]) {
    if (!c["significant"].get<bool>()) {
      ++unclear;
      continue;
    }
    EXPECT_NE(all.find(strip_spaces(c["sentence"].get<std::string>())), std::string::npos) << c["sentence"];
  }
  if (unclear > 0) {  // one scenario and back end in this fixture
    EXPECT_NE(all.find(strip_spaces(std::to_string(unclear) + " other comparison")), std::string::npos) << unclear;
  }
  for (const auto& g : json_["groups"]) EXPECT_NE(all.find(g["planner"].get<std::string>()), std::string::npos);
  EXPECT_NE(all.find("f000000000000001"), std::string::npos);  // the failed trial is listed
}

TEST_F(ReportTest, SeveralDatabasesGiveTheSameGroups) {
  // the campaign split by seed into two files, and read together with a duplicate
  const std::string part_a = (root_ / "a.db").string(), part_b = (root_ / "b.db").string();
  fs::copy_file(db_, part_a, fs::copy_options::overwrite_existing);
  fs::copy_file(db_, part_b, fs::copy_options::overwrite_existing);
  for (const auto& [path, where] : {std::pair{part_a, "seed = 3"}, std::pair{part_b, "seed <> 3"}}) {
    ASSERT_EQ(testing::execute_sql(path, "PRAGMA foreign_keys = ON; DELETE FROM trials WHERE " + std::string(where)),
              SQLITE_OK);
  }
  ReportOptions options;
  options.databases = {part_a, part_b, db_};
  const Report split = build_report(options);
  EXPECT_EQ(split.data.duplicates_skipped, static_cast<int>(report_->data.trials.size()));
  ASSERT_EQ(split.groups.size(), report_->groups.size());
  for (std::size_t i = 0; i < split.groups.size(); ++i) {
    EXPECT_EQ(split.groups[i].key, report_->groups[i].key);
    EXPECT_EQ(split.groups[i].trials, report_->groups[i].trials);
    EXPECT_NEAR(split.groups[i].exploration_time_s.mean, report_->groups[i].exploration_time_s.mean, 1e-9);
    EXPECT_NEAR(split.groups[i].time_to_90_s.mean, report_->groups[i].time_to_90_s.mean, 1e-9);
  }
}

TEST_F(ReportTest, BaselineFlagsOnlyWhatChangedBeyondItsInterval) {
  ReportOptions same;
  same.databases = {db_};
  same.baseline = db_;
  const Report unchanged = build_report(same);
  EXPECT_FALSE(unchanged.baseline.changes.empty());
  EXPECT_EQ(unchanged.baseline.changed_count(), 0);

  const std::string slow = (root_ / "slow-baseline.db").string();
  record_slow_baseline(slow);
  ReportOptions options;
  options.title = "with baseline";
  options.databases = {db_};
  options.baseline = slow;
  Report r = build_report(options);
  const fs::path out = root_ / "out-baseline";
  PictureOptions no_pictures;
  no_pictures.thumbnails = no_pictures.video = false;
  write_report(r, out.string(), no_pictures);
  const auto j = nlohmann::json::parse(read_file(out / "report.json"));
  bool flagged = false;
  for (const auto& c : j["baseline"]["changes"]) {
    if (c["metric"] == "exploration_time_s" && c["planner"] == "nearest-frontier" && c["robots"] == 1) {
      flagged = c["changed"].get<bool>() && c["better"].get<bool>();
      EXPECT_NEAR(c["baseline"].get<double>(), 10100.0, 1e-9);
    }
  }
  EXPECT_TRUE(flagged);
  EXPECT_EQ(j["baseline"]["only_current"].size(), kPlanners.size() * kTeams.size() - 1);
  EXPECT_NE(read_file(out / "index.html").find("CHANGED, better"), std::string::npos);
}

}  // namespace
}  // namespace explora::report
