// The report's consistency and association numbers over real trials (small, 1 robot, EKF, three
// seeds, and one SLAM-none trial that must add nothing): the NEES-over-time chart and its band
// against SQL over team_steps, the consistency table with its bounds stated, and report.json's
// precision and recall against the trials' metrics_json. A second store, whose EKF state may
// hold only 5 landmarks, shows the map-full column.
#include <cairo.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "explora/report/chi_square.h"
#include "explora/report/format.h"
#include "explora/report/report.h"
#include "explora/report/tables.h"
#include "support/files.h"
#include "support/shell.h"

namespace explora::report {
namespace {

using testing::read_file;
using testing::shell;

namespace fs = std::filesystem;

const std::vector<int> kEkfSeeds = {1, 2, 3};

void run_trial(const std::string& db, const std::string& slam, int seed, const std::string& extra = "") {
  const std::string cmd = std::string(EXPLORA_BINARY) + " run small --robots 1 --slam " + slam + " --seed " +
                          std::to_string(seed) + " " + extra + " --db " + db + " --json";
  std::string out;
  ASSERT_EQ(shell(cmd, &out), 0) << cmd << "\n" << out;
}

// a read-only connection to a store, opened once: the NEES check runs a query per time
class StoreQuery {
 public:
  explicit StoreQuery(const std::string& path) { EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK); }
  ~StoreQuery() { sqlite3_close(db_); }
  // one row of doubles (NaN for NULL) of a query, ?1 = slam, ?2 = time
  std::vector<double> row(const std::string& sql, const std::string& slam, double time = 0) {
    sqlite3_stmt* s = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(db_) << "\n" << sql;
    sqlite3_bind_text(s, 1, slam.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_double(s, 2, time);
    std::vector<double> out;
    if (sqlite3_step(s) == SQLITE_ROW)
      for (int c = 0; c < sqlite3_column_count(s); ++c)
        out.push_back(sqlite3_column_type(s, c) == SQLITE_NULL ? NAN : sqlite3_column_double(s, c));
    sqlite3_finalize(s);
    return out;
  }

 private:
  sqlite3* db_ = nullptr;
};

// COUNT and AVG of a metrics_json value over the finished trials of one back end
std::vector<double> metric_sql(const std::string& db, const std::string& metric, const std::string& slam) {
  const std::string v = "json_extract(metrics_json, '$." + metric + "')";
  return StoreQuery(db).row("SELECT COUNT(" + v + "), AVG(" + v + ") FROM trials WHERE status = 'finished' AND slam = ?1", slam);
}

// at time ?2, per finished trial of back end ?1 still running (its last NEES step at or after
// ?2), its latest step at or before ?2: the sum of the robots' NEES and their number
constexpr const char* kNeesAt = R"sql(
  SELECT SUM(s.nees), SUM(s.nees_dof / 3) FROM team_steps s JOIN trials t ON t.trial_id = s.trial_id
  WHERE t.status = 'finished' AND t.slam = ?1 AND s.nees_dof >= 3
    AND s.time = (SELECT MAX(u.time) FROM team_steps u WHERE u.trial_id = s.trial_id AND u.nees_dof >= 3 AND u.time <= ?2)
    AND (SELECT MAX(v.time) FROM team_steps v WHERE v.trial_id = s.trial_id AND v.nees_dof >= 3) >= ?2)sql";

const nlohmann::json& group_of(const nlohmann::json& report, const std::string& slam) {
  for (const auto& g : report["groups"])
    if (g["slam"] == slam) return g;
  static const nlohmann::json none;
  ADD_FAILURE() << "no group with slam " << slam;
  return none;
}

double number(const nlohmann::json& j) { return j.is_null() ? NAN : j.get<double>(); }

class ReportConsistencyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("explora_report_consistency_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    db_ = (root_ / "ekf.db").string();
    for (int seed : kEkfSeeds) run_trial(db_, "ekf", seed);
    run_trial(db_, "none", 1);
    capped_db_ = (root_ / "capped.db").string();
    run_trial(capped_db_, "ekf", 1, "--set slam.ekf.max_landmarks=5");

    ReportOptions options;
    options.databases = {db_};
    report_ = new Report(build_report(options));
    dir_ = root_ / "out";
    PictureOptions pictures;
    pictures.thumbnails = pictures.video = false;  // not what this test reads
    write_report(*report_, dir_.string(), pictures);
    json_ = nlohmann::json::parse(read_file(dir_ / "report.json"));
    options.databases = {capped_db_};
    capped_ = new Report(build_report(options));
  }
  static void TearDownTestSuite() {
    delete report_;
    delete capped_;
    fs::remove_all(root_);
  }

  static const Figure* nees_figure(const std::string& slam) {
    for (const Figure& f : report_->figures)
      if (f.id.find("_nees") != std::string::npos && f.section.find("SLAM " + slam) != std::string::npos) return &f;
    return nullptr;
  }

  static fs::path root_, dir_;
  static std::string db_, capped_db_;
  static Report *report_, *capped_;
  static nlohmann::json json_;
};
fs::path ReportConsistencyTest::root_, ReportConsistencyTest::dir_;
std::string ReportConsistencyTest::db_, ReportConsistencyTest::capped_db_;
Report* ReportConsistencyTest::report_ = nullptr;
Report* ReportConsistencyTest::capped_ = nullptr;
nlohmann::json ReportConsistencyTest::json_;

TEST_F(ReportConsistencyTest, NeesOverTimeIsTheMeanOfTheStepsSqlFindsWithItsBand) {
  const auto& nees = group_of(json_, "ekf")["nees_over_time"];
  ASSERT_GE(nees["time_s"].size(), 10u);
  int full = 0;
  StoreQuery store(db_);
  for (std::size_t k = 0; k < nees["time_s"].size(); ++k) {
    const double t = nees["time_s"][k].get<double>();
    const std::vector<double> sql = store.row(kNeesAt, "ekf", t);
    ASSERT_EQ(sql.size(), 2u);
    const int count = nees["count"][k].get<int>();
    EXPECT_EQ(count, sql[1]) << "t = " << t;
    EXPECT_NEAR(number(nees["mean"][k]), sql[0] / sql[1], 1e-9 * std::max(1.0, sql[0] / sql[1])) << "t = " << t;
    const Interval band = nees_band(count);
    EXPECT_DOUBLE_EQ(number(nees["low"][k]), band.low);
    EXPECT_DOUBLE_EQ(number(nees["high"][k]), band.high);
    EXPECT_LE(count, static_cast<int>(kEkfSeeds.size()));  // one robot per trial
    full += count == static_cast<int>(kEkfSeeds.size());
  }
  EXPECT_GT(full, 0);  // early on every trial is running
  // SLAM none has no NEES: nothing over time, and no chart
  EXPECT_TRUE(group_of(json_, "none")["nees_over_time"]["time_s"].empty());
  EXPECT_EQ(nees_figure("none"), nullptr);
}

TEST_F(ReportConsistencyTest, NeesChartIsWrittenWithItsTitleBandAndCaption) {
  const Figure* f = nees_figure("ekf");
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(chart_title(f->chart), "Pose NEES over time, 1 robot (small, SLAM ekf)");
  EXPECT_NE(f->caption.find("share no trajectory"), std::string::npos) << f->caption;
  EXPECT_NE(f->caption.find("explora consistency"), std::string::npos) << f->caption;
  const fs::path svg = dir_ / ("charts/" + f->id + ".svg");
  ASSERT_TRUE(fs::exists(svg));
  EXPECT_GT(fs::file_size(svg), 1000u);
  bool listed = false;
  for (const auto& j : json_["figures"]) listed |= j["id"] == f->id && j["title"] == chart_title(f->chart);
  EXPECT_TRUE(listed);

  const auto& chart = std::get<BandChart>(f->chart);
  EXPECT_TRUE(chart.log_y);
  EXPECT_EQ(chart.reference, 3.0);
  ASSERT_EQ(chart.series.size(), 1u);
  const auto& nees = group_of(json_, "ekf")["nees_over_time"];
  ASSERT_EQ(chart.series[0].x.size(), nees["time_s"].size());
  for (std::size_t k = 0; k < chart.series[0].x.size(); ++k) {
    EXPECT_DOUBLE_EQ(chart.series[0].low[k], number(nees["low"][k]));
    EXPECT_DOUBLE_EQ(chart.series[0].high[k], number(nees["high"][k]));
  }

  // the band is drawn: pixels of the first series' colour at 18% over white, none without it
  auto band_pixels = [](const BandChart& c) {
    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 900, 480);
    cairo_t* cr = cairo_create(s);
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
    draw_chart(cr, c, 900, 480);
    cairo_destroy(cr);
    cairo_surface_flush(s);
    const unsigned colour = series_colour(0);
    int n = 0;
    const unsigned char* data = cairo_image_surface_get_data(s);
    for (int y = 0; y < 480; ++y)
      for (int x = 0; x < 900; ++x) {
        const auto px = *(reinterpret_cast<const std::uint32_t*>(data + y * cairo_image_surface_get_stride(s)) + x);
        bool near = true;
        for (int shift : {0, 8, 16}) {
          const double expected = 0.18 * ((colour >> shift) & 0xff) + 0.82 * 255;
          near &= std::fabs(static_cast<double>((px >> shift) & 0xff) - expected) <= 2;
        }
        n += near;
      }
    cairo_surface_destroy(s);
    return n;
  };
  EXPECT_GT(band_pixels(chart), 2000);
  BandChart without = chart;
  for (auto& s : without.series) std::fill(s.low.begin(), s.low.end(), NAN), std::fill(s.high.begin(), s.high.end(), NAN);
  EXPECT_LT(band_pixels(without), 50);
}

TEST_F(ReportConsistencyTest, TableStatesTheBoundsAndShowsTheTrialsMetrics) {
  const Table t = consistency_table(*report_);
  const std::vector<std::string> expected = {"NEES mean (consistent: 3)", "95% CI", "NEES in [0.216, 9.35] (consistent: 95%)",
                                             "assoc. precision", "assoc. recall"};
  for (const std::string& h : expected)
    EXPECT_NE(std::find(t.header.begin(), t.header.end(), h), t.header.end()) << h;
  EXPECT_EQ(std::find(t.header.begin(), t.header.end(), "map full"), t.header.end());  // the cap was never hit
  EXPECT_NE(t.note.find("averages 3"), std::string::npos) << t.note;
  EXPECT_NE(t.note.find("[0.216, 9.35]"), std::string::npos) << t.note;
  ASSERT_EQ(t.rows.size(), 1u);  // the ekf group; SLAM none has no row
  auto column = [&](const Table& table, const std::string& name) {
    return static_cast<std::size_t>(std::find(table.header.begin(), table.header.end(), name) - table.header.begin());
  };
  const auto& row = t.rows[0];
  EXPECT_EQ(row[1], "ekf");
  for (const auto& [name, metric] : {std::pair{"assoc. precision", "association_precision"},
                                     std::pair{"assoc. recall", "association_recall"},
                                     std::pair{"NEES in [0.216, 9.35] (consistent: 95%)", "nees_in_bounds_fraction"}}) {
    const std::vector<double> sql = metric_sql(db_, metric, "ekf");
    EXPECT_EQ(sql[0], static_cast<double>(kEkfSeeds.size())) << metric;
    EXPECT_EQ(row[column(t, name)], format_value(sql[1], metric_info(metric))) << metric;
  }
  EXPECT_EQ(row[column(t, "NEES mean (consistent: 3)")],
            format_number(metric_sql(db_, "nees_mean", "ekf")[1], metric_info("nees_mean")));

  const std::string html = read_file(dir_ / "index.html");
  EXPECT_NE(html.find("<h2 id=\"consistency\">"), std::string::npos);
  EXPECT_NE(html.find("<th>NEES in [0.216, 9.35] (consistent: 95%)</th>"), std::string::npos);
  bool pdf_page = false;
  for (const auto& p : json_["pdf_pages"]) pdf_page |= p == t.title;
  EXPECT_TRUE(pdf_page);
}

TEST_F(ReportConsistencyTest, MapFullColumnAppearsWhenTheCapWasHit) {
  const std::vector<double> rejected = metric_sql(capped_db_, "landmarks_rejected_full", "ekf");
  ASSERT_GT(rejected[1], 0) << "a 5-landmark state on small must refuse landmarks";
  const Table t = consistency_table(*capped_);
  const auto it = std::find(t.header.begin(), t.header.end(), "map full");
  ASSERT_NE(it, t.header.end());
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0][static_cast<std::size_t>(it - t.header.begin())],
            format_number(rejected[1], metric_info("landmarks_rejected_full")));
  EXPECT_NE(t.note.find("max_landmarks"), std::string::npos);
}

TEST_F(ReportConsistencyTest, JsonCarriesPrecisionAndRecallOfTheTrials) {
  for (const char* metric : {"association_precision", "association_recall", "association_true", "association_false",
                             "association_missed", "association_duplicates", "landmarks_rejected_full"}) {
    const std::vector<double> sql = metric_sql(db_, metric, "ekf");
    const auto& m = group_of(json_, "ekf")["metrics"][metric];
    EXPECT_EQ(m["n"].get<double>(), sql[0]) << metric;
    EXPECT_NEAR(number(m["mean"]), sql[1], 1e-12 * std::max(1.0, std::fabs(sql[1]))) << metric;
  }
  // precision and recall are fractions of real matches: defined for every EKF trial here
  EXPECT_EQ(group_of(json_, "ekf")["metrics"]["association_precision"]["n"], kEkfSeeds.size());
  const auto& none = group_of(json_, "none")["metrics"]["association_precision"];
  EXPECT_EQ(none["n"].get<double>(), metric_sql(db_, "association_precision", "none")[0]);
}

}  // namespace
}  // namespace explora::report
