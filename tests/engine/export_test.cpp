// Trial exports, read back by parsers written here from the formats' definitions
// (../shared/docs/ecosystem.md): TUM's 8 columns, g2o's vertex and edge lines, map_server maps.
#include "explora/export.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "explora/error.h"
#include "explora/ros_map.h"
#include "explora/store.h"
#include "explora/trial.h"

namespace fs = std::filesystem;
using namespace explora;

namespace {

std::vector<std::string> lines_of(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> fields(const std::string& line, char sep = ' ') {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, sep)) out.push_back(field);
  return out;
}

class ExportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("explora_export_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    scenario_ = new Scenario(load_scenario("small"));
    TrialConfig c;
    apply_scenario_defaults(c, *scenario_);
    c.robots = 2;
    c.planner.name = "nearest-frontier";
    c.slam.backend = "ekf";
    c.simulation.max_steps = 120;
    c.recording.grid_every = 50;
    config_ = c;
    auto store = Store::open((dir_ / "t.db").string(), OpenMode::kReadWrite);
    auto recorder = store->make_recorder();
    Trial trial(*scenario_, c);
    trial_id_ = trial.info().trial_id;
    trial.run(recorder.get());
  }
  static void TearDownTestSuite() {
    fs::remove_all(dir_);
    delete scenario_;
  }
  std::unique_ptr<Store> store() const { return Store::open((dir_ / "t.db").string(), OpenMode::kReadOnly); }

  static fs::path dir_;
  static Scenario* scenario_;
  static TrialConfig config_;
  static std::string trial_id_;
};
fs::path ExportTest::dir_;
Scenario* ExportTest::scenario_ = nullptr;
TrialConfig ExportTest::config_;
std::string ExportTest::trial_id_;

}  // namespace

TEST_F(ExportTest, TumFilesHaveEightColumnsAndMatchTheRecordedPoses) {
  const auto s = store();
  const fs::path out = dir_ / "tum";
  const std::vector<std::string> files = export_trial(*s, trial_id_, "tum", out.string());
  EXPECT_EQ(files.size(), 4u);
  const std::vector<StoredRobotStep> steps = s->robot_steps(trial_id_);
  for (int r = 0; r < 2; ++r) {
    for (const char* kind : {"true", "estimated"}) {
      const std::vector<std::string> lines = lines_of(out / ("robot" + std::to_string(r) + "_" + kind + ".tum"));
      std::vector<StoredRobotStep> mine;
      for (const auto& st : steps)
        if (st.robot == r) mine.push_back(st);
      std::size_t row = 0;
      double last_time = -1.0;
      for (const std::string& line : lines) {
        if (line.starts_with("#")) continue;
        // evo: exactly 8 entries, no trailing delimiter
        ASSERT_FALSE(line.ends_with(" ")) << line;
        const std::vector<std::string> f = fields(line);
        ASSERT_EQ(f.size(), 8u) << line;
        std::vector<double> v;
        for (const std::string& x : f) v.push_back(std::stod(x));
        EXPECT_GT(v[0], last_time);
        last_time = v[0];
        EXPECT_EQ(v[3], 0.0);
        EXPECT_EQ(v[4], 0.0);
        EXPECT_EQ(v[5], 0.0);
        EXPECT_NEAR(v[6] * v[6] + v[7] * v[7], 1.0, 1e-6);
        ASSERT_LT(row, mine.size());
        const Pose2& p = std::string(kind) == "true" ? mine[row].record.true_pose : mine[row].record.estimated_pose;
        EXPECT_NEAR(v[1], p.x, 1e-6);
        EXPECT_NEAR(v[2], p.y, 1e-6);
        EXPECT_NEAR(wrap_angle(2.0 * std::atan2(v[6], v[7]) - p.theta), 0.0, 1e-6);
        EXPECT_NEAR(v[0], mine[row].step * config_.simulation.dt, 1e-6);
        ++row;
      }
      EXPECT_EQ(row, mine.size());
    }
  }
}

TEST_F(ExportTest, G2oGraphIsWellFormed) {
  const auto s = store();
  const fs::path out = dir_ / "g2o";
  export_trial(*s, trial_id_, "g2o", out.string());
  std::map<int, std::string> vertex_kind;
  int se2_edges = 0, xy_edges = 0, fixed = 0;
  std::vector<std::vector<std::string>> edges;
  for (const std::string& line : lines_of(out / "graph.g2o")) {
    if (line.empty() || line.starts_with("#")) continue;
    const std::vector<std::string> f = fields(line);
    if (f[0] == "VERTEX_SE2") {
      ASSERT_EQ(f.size(), 5u) << line;
      EXPECT_TRUE(vertex_kind.emplace(std::stoi(f[1]), f[0]).second) << "duplicate id " << line;
    } else if (f[0] == "VERTEX_XY") {
      ASSERT_EQ(f.size(), 4u) << line;
      EXPECT_TRUE(vertex_kind.emplace(std::stoi(f[1]), f[0]).second) << "duplicate id " << line;
    } else if (f[0] == "EDGE_SE2") {
      ASSERT_EQ(f.size(), 12u) << line;  // ids, dx dy dtheta, 6 upper-triangular information entries
      ++se2_edges;
      edges.push_back(f);
    } else if (f[0] == "EDGE_SE2_XY") {
      ASSERT_EQ(f.size(), 8u) << line;  // ids, dx dy, 3 information entries
      ++xy_edges;
      edges.push_back(f);
    } else if (f[0] == "FIX") {
      ++fixed;
    } else {
      FAIL() << "unexpected line " << line;
    }
  }
  const std::size_t poses = s->robot_steps(trial_id_).size();
  const std::size_t landmarks = s->landmarks(trial_id_).size();
  ASSERT_GT(landmarks, 0u);
  std::size_t se2 = 0, xy = 0;
  for (const auto& [id, kind] : vertex_kind) (kind == "VERTEX_SE2" ? se2 : xy)++;
  EXPECT_EQ(se2, poses);
  EXPECT_EQ(xy, landmarks);
  EXPECT_EQ(fixed, 2);
  EXPECT_EQ(se2_edges, static_cast<int>(poses) - 2);  // a chain per robot
  EXPECT_EQ(xy_edges, static_cast<int>(landmarks));
  for (const auto& e : edges) {
    EXPECT_EQ(vertex_kind.at(std::stoi(e[1])), "VERTEX_SE2");
    EXPECT_EQ(vertex_kind.at(std::stoi(e[2])), e[0] == "EDGE_SE2" ? "VERTEX_SE2" : "VERTEX_XY");
    // information matrices are positive definite
    if (e[0] == "EDGE_SE2_XY") {
      const double a = std::stod(e[5]), b = std::stod(e[6]), c = std::stod(e[7]);
      EXPECT_GT(a, 0.0);
      EXPECT_GT(a * c - b * b, 0.0);
    }
  }
}

TEST_F(ExportTest, RosMapsReadBackAsTheTruthAndTheLastGrid) {
  const auto s = store();
  const fs::path out = dir_ / "maps";
  EXPECT_EQ(export_trial(*s, trial_id_, "ros-map", out.string()).size(), 4u);
  const OccupancyMap truth = load_ros_map((out / "true_map.yaml").string());
  const World world(*scenario_, config_.grid.resolution, config_.grid.margin);
  ASSERT_EQ(truth.geometry.width, world.geometry().width);
  ASSERT_EQ(truth.geometry.height, world.geometry().height);
  EXPECT_NEAR(truth.geometry.origin_x, world.geometry().origin_x, 1e-9);
  EXPECT_NEAR(truth.geometry.origin_y, world.geometry().origin_y, 1e-9);
  for (int i = 0; i < world.geometry().size(); ++i) {
    ASSERT_EQ(truth.cells[i] == kMapOccupied, world.occupied()[i] != 0) << i;
  }
  const OccupancyMap estimated = load_ros_map((out / "estimated_map.yaml").string());
  const StoredGrid last = s->grids(trial_id_).back();
  ASSERT_EQ(estimated.cells.size(), last.states.size());
  int known = 0;
  for (std::size_t i = 0; i < last.states.size(); ++i) {
    const auto st = static_cast<CellState>(last.states[i]);
    const std::int8_t expected = st == CellState::kFree ? kMapFree : st == CellState::kOccupied ? kMapOccupied : kMapUnknown;
    ASSERT_EQ(estimated.cells[i], expected) << i;
    known += st != CellState::kUnknown;
  }
  EXPECT_GT(known, 100);
}

TEST_F(ExportTest, LandmarkCsvHasOneRowPerEstimate) {
  const auto s = store();
  const fs::path out = dir_ / "csv";
  export_trial(*s, trial_id_, "csv", out.string());
  const std::vector<std::string> lines = lines_of(out / "landmarks.csv");
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "id,true_id,x,y,z,var_x,var_y,var_z");
  const std::vector<LandmarkEstimate> lms = s->landmarks(trial_id_);
  ASSERT_EQ(lines.size(), lms.size() + 1);
  std::set<int> ids;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = fields(lines[i], ',');
    ASSERT_EQ(f.size(), 8u);
    EXPECT_TRUE(ids.insert(std::stoi(f[0])).second);
    EXPECT_NEAR(std::stod(f[2]), lms[i - 1].position.x(), 1e-6);
    EXPECT_GE(std::stod(f[5]), 0.0);
    // the estimates sit near the scenario's true landmark they were created from
    const int true_id = std::stoi(f[1]);
    ASSERT_GE(true_id, 0);
    ASSERT_LT(true_id, static_cast<int>(scenario_->landmarks.size()));
    EXPECT_LT((scenario_->landmarks[true_id].position.head<2>() - lms[i - 1].position.head<2>()).norm(), 1.0);
  }
}

TEST_F(ExportTest, UnknownTrialOrFormatIsAnInputError) {
  const auto s = store();
  EXPECT_THROW(export_trial(*s, "0000000000000000", "tum", (dir_ / "x").string()), InputError);
  EXPECT_THROW(export_trial(*s, trial_id_, "kitti", (dir_ / "x").string()), InputError);
}
