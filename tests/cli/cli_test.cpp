// The `explora` command, run as a user would run it.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sqlite3.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "support/shell.h"
#include "support/raw_sql.h"

namespace {

namespace fs = std::filesystem;

using Output = explora::testing::CommandOutput;

Output run(const std::string& args) { return explora::testing::run_shell(std::string(EXPLORA_BINARY) + " " + args); }

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("explora_cli_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

TEST(Cli, ListShowsStrategiesBackEndsAndScenarios) {
  const Output o = run("list --fields");
  EXPECT_EQ(o.status, 0) << o.text;
  for (const char* s : {"nearest-frontier", "none", "small", "blocks", "rooms", "planner.path_cost.inflate_cells"})
    EXPECT_NE(o.text.find(s), std::string::npos) << s;
}

// docs/config.md is a hand-written preamble and then, to its last byte, what `explora list
// --markdown` prints: a field added, renamed or given a new default without regenerating the
// page fails here
TEST(Cli, DocsConfigMdIsTheListOutput) {
  const Output o = explora::testing::run_shell(std::string(EXPLORA_BINARY) + " list --markdown 2>/dev/null");
  ASSERT_EQ(o.status, 0) << o.text;
  ASSERT_GT(o.text.size(), 1000u);
  std::ifstream in(fs::path(EXPLORA_SOURCE_DIR) / "docs" / "config.md");
  ASSERT_TRUE(in) << "docs/config.md not found";
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const bool ends_with = page.size() >= o.text.size() && page.compare(page.size() - o.text.size(), o.text.size(), o.text) == 0;
  if (ends_with) return;
  // say where: the first line that differs, counted from where the list's output begins
  const std::string first = o.text.substr(0, o.text.find('\n'));
  const std::size_t start = page.find(first);
  ASSERT_NE(start, std::string::npos) << "docs/config.md lacks the first line of `explora list --markdown`: " << first;
  std::istringstream want(o.text), have(page.substr(start));
  std::string a, b;
  int line = 0;
  bool more_want = true, more_have = true;
  do {
    ++line;
    more_want = static_cast<bool>(std::getline(want, a));
    more_have = static_cast<bool>(std::getline(have, b));
  } while (more_want && more_have && a == b);
  ADD_FAILURE() << "docs/config.md is not the output of `explora list --markdown` after its preamble; line " << line
                << " of that output:\n  list:     " << (more_want ? a : "(ended)") << "\n  the page: " << (more_have ? b : "(ended)")
                << "\nregenerate it: keep the preamble and append `explora list --markdown`";
}

// the version of the explora command: the project's, plus the commit (version.h)
std::string cli_version() {
  const Output o = run("--version");
  EXPECT_EQ(o.status, 0) << o.text;
  const std::regex form(R"(explora (\d+\.\d+\.\d+(\+g[0-9a-f]{12}(\.dirty)?)?)\n)");
  std::smatch m;
  EXPECT_TRUE(std::regex_match(o.text, m, form)) << o.text;
  return m.size() > 1 ? m[1].str() : "";
}

TEST(Cli, VersionNamesTheBuild) { EXPECT_FALSE(cli_version().empty()); }

TEST(Cli, RunPrintsJsonAndRecordsTheTrialOnce) {
  const fs::path db = temp_dir() / "run.db";
  fs::remove(db);
  const Output first = run("run small --robots 1 --seed 3 --db " + db.string() + " --json");
  ASSERT_EQ(first.status, 0) << first.text;
  const auto j = nlohmann::json::parse(first.text);
  for (const char* k : {"trial_id", "status", "termination", "exploration_time_s", "steps", "explored_fraction",
                        "path_length_m"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["status"], "finished");
  EXPECT_EQ(j["already_recorded"], false);
  EXPECT_GE(j["explored_fraction"].get<double>(), 0.95);

  // the same inputs are the same trial: it is read back, not run again
  const Output again = run("run small --robots 1 --seed 3 --db " + db.string() + " --json");
  ASSERT_EQ(again.status, 0) << again.text;
  const auto k = nlohmann::json::parse(again.text);
  EXPECT_EQ(k["already_recorded"], true);
  EXPECT_EQ(k["trial_id"], j["trial_id"]);
  EXPECT_EQ(k["steps"], j["steps"]);
  EXPECT_EQ(k["exploration_time_s"], j["exploration_time_s"]);
  EXPECT_EQ(k["code_version"], cli_version());

  // recorded by another build, it is still read back, with a warning that names both builds
  ASSERT_EQ(explora::testing::execute_sql(db, "UPDATE trials SET code_version = '0.0.9+gold'"), SQLITE_OK);
  const Output old = run("run small --robots 1 --seed 3 --db " + db.string());
  ASSERT_EQ(old.status, 0) << old.text;
  EXPECT_NE(old.text.find("warning: trial " + j["trial_id"].get<std::string>() + " in " + db.string() +
                          " was recorded by explora 0.0.9+gold, not by this build (" + cli_version() + ")"),
            std::string::npos)
      << old.text;
  EXPECT_NE(old.text.find("already recorded"), std::string::npos) << old.text;

  const Output summary = run("summary " + db.string());
  EXPECT_EQ(summary.status, 0) << summary.text;
  EXPECT_NE(summary.text.find(j["trial_id"].get<std::string>()), std::string::npos);
  EXPECT_NE(summary.text.find("1 trials, 0 failed"), std::string::npos) << summary.text;
}

TEST(Cli, SetOverrideReachesTheTrial) {
  const fs::path db = temp_dir() / "set.db";
  fs::remove(db);
  const Output o = run("run small --set simulation.max_steps=10 --db " + db.string() + " --json");
  ASSERT_EQ(o.status, 0) << o.text;
  const auto j = nlohmann::json::parse(o.text);
  EXPECT_EQ(j["steps"], 10);
  EXPECT_EQ(j["termination"], "step_cap");
}

// --threads changes how fast a trial runs, never what it records: one trial id, read back
TEST(Cli, RunOnSeveralThreadsIsTheSameTrial) {
  const fs::path dir = temp_dir();
  const Output one = run("run small --robots 3 --seed 2 --threads 1 --db " + (dir / "t1.db").string() + " --json");
  const Output two = run("run small --robots 3 --seed 2 --threads 2 --db " + (dir / "t2.db").string() + " --json");
  ASSERT_EQ(one.status, 0) << one.text;
  ASSERT_EQ(two.status, 0) << two.text;
  const auto a = nlohmann::json::parse(one.text), b = nlohmann::json::parse(two.text);
  EXPECT_EQ(a["trial_id"], b["trial_id"]);
  EXPECT_EQ(a["steps"], b["steps"]);
  EXPECT_EQ(a["explored_fraction"], b["explored_fraction"]);
  EXPECT_EQ(a["path_length_m"], b["path_length_m"]);
  const Output again = run("run small --robots 3 --seed 2 --threads 2 --db " + (dir / "t1.db").string() + " --json");
  ASSERT_EQ(again.status, 0) << again.text;
  EXPECT_EQ(nlohmann::json::parse(again.text)["already_recorded"], true);

  const Output negative = run("run small --threads -1 --db " + (dir / "t3.db").string());
  EXPECT_EQ(negative.status, 2) << negative.text;
  EXPECT_NE(negative.text.find("--threads"), std::string::npos) << negative.text;
}

TEST(Cli, CoverageSetsWhatTheRobotsSawBesideWhatTheirGridShows) {
  const fs::path dir = temp_dir();
  const std::string db = (dir / "c.db").string();
  const Output ekf = run("run blocks --robots 1 --slam ekf --seed 3 --set simulation.max_steps=900 --db " + db + " --json");
  const Output none = run("run blocks --robots 1 --slam none --seed 3 --set simulation.max_steps=900 --db " + db + " --json");
  ASSERT_EQ(ekf.status, 0) << ekf.text;
  ASSERT_EQ(none.status, 0) << none.text;
  const Output out = run("coverage " + db + " --json");
  ASSERT_EQ(out.status, 0) << out.text;
  std::map<std::string, nlohmann::json> rows;
  std::istringstream lines(out.text);
  for (std::string line; std::getline(lines, line);) {
    const auto j = nlohmann::json::parse(line);
    rows[j["slam"].get<std::string>()] = j;
  }
  ASSERT_EQ(rows.size(), 2u) << out.text;
  // with the true pose the team's grid is the one drawn at the true poses, bar the laser's noise
  EXPECT_NEAR(rows["none"]["seen_fraction"].get<double>(), rows["none"]["explored_fraction"].get<double>(), 0.005);
  EXPECT_EQ(rows["none"]["explored_fraction"], nlohmann::json::parse(none.text)["explored_fraction"]);
  EXPECT_GT(rows["none"]["poses"].get<long>(), 100);
  // the same robot on the same seed with the EKF drives elsewhere, and its grid drifts: what it saw
  // is measured apart from what its grid shows
  EXPECT_GT(rows["ekf"]["seen_fraction"].get<double>(), 0.0);
  EXPECT_EQ(rows["ekf"]["reachable_cells"], rows["none"]["reachable_cells"]);

  const Output table = run("coverage " + db + " --trial " + nlohmann::json::parse(ekf.text)["trial_id"].get<std::string>());
  ASSERT_EQ(table.status, 0) << table.text;
  EXPECT_NE(table.text.find("seen"), std::string::npos) << table.text;
  EXPECT_NE(table.text.find(" ekf "), std::string::npos) << table.text;
  const Output missing = run("coverage " + db + " --trial 0000000000000000");
  EXPECT_EQ(missing.status, 2) << missing.text;
  EXPECT_NE(missing.text.find("0000000000000000"), std::string::npos) << missing.text;
}

TEST(Cli, BadInputGivesExitTwoAndAPreciseMessage) {
  const fs::path dir = temp_dir();
  const Output unknown = run("run small --set laser.beamz=3 --db " + (dir / "x.db").string());
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.text.find("laser.beamz"), std::string::npos) << unknown.text;
  EXPECT_NE(unknown.text.find("unknown key"), std::string::npos) << unknown.text;

  const fs::path bad = dir / "bad.yaml";
  std::ofstream(bad) << "name: bad\nbounds: [0, 0, 10, 10]\nwalls: [[0, 0, 10, 0]]\nrobots: {starts: [[1, 1, zero]]}\n";
  const Output check = run("scenario check " + bad.string());
  EXPECT_EQ(check.status, 2);
  EXPECT_NE(check.text.find(bad.string() + ":4:"), std::string::npos) << check.text;

  const Output missing = run("scenario check " + (dir / "nope.yaml").string());
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.text.find("nope.yaml"), std::string::npos) << missing.text;

  const Output planner = run("run small --planner teleport --db " + (dir / "y.db").string());
  EXPECT_EQ(planner.status, 2);
  EXPECT_NE(planner.text.find("teleport"), std::string::npos) << planner.text;
}

TEST(Cli, ScenarioCheckDescribesBundledScenarios) {
  for (const char* name : {"small", "blocks", "rooms"}) {
    const Output o = run(std::string("scenario check ") + name);
    EXPECT_EQ(o.status, 0) << o.text;
    EXPECT_NE(o.text.find("landmarks"), std::string::npos);
  }
}

}  // namespace
