// A database that cannot take a trial, for real: a file system that fills up (a small tmpfs
// where the test may mount one, else a file-size limit, ulimit -f), and a read-only database (a
// read-only mount, else file modes). Each ends with a clear error, exit status 3 or 2, an intact
// file and no half trial; the same command then records the trial where there is room.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "support/shell.h"

namespace {

namespace fs = std::filesystem;

using Output = explora::testing::CommandOutput;

Output sh(const std::string& command) { return explora::testing::run_shell("bash -c '" + command + "'"); }

std::string query(const fs::path& db, const std::string& sql, bool on_read_only_mount = false) {
  sqlite3* h = nullptr;
  // immutable on a read-only mount, where the WAL index cannot be created
  const std::string uri = "file:" + db.string() + (on_read_only_mount ? "?immutable=1" : "");
  if (sqlite3_open_v2(uri.c_str(), &h, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr) != SQLITE_OK) return "open failed";
  sqlite3_stmt* s = nullptr;
  std::string out = "prepare failed";
  if (sqlite3_prepare_v2(h, sql.c_str(), -1, &s, nullptr) == SQLITE_OK)
    out = sqlite3_step(s) == SQLITE_ROW ? reinterpret_cast<const char*>(sqlite3_column_text(s, 0)) : "";
  sqlite3_finalize(s);
  sqlite3_close(h);
  return out;
}

// a run that writes a lot: a grid snapshot every step
const std::string kHeavyRun = std::string(EXPLORA_BINARY) +
                              " run blocks --robots 3 --set recording.grid_every=1 --set simulation.max_steps=400";

class StoreFailure : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("explora_store_failure_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "mnt");
  }
  void TearDown() override {
    if (mounted_) ::umount2((dir_ / "mnt").c_str(), MNT_DETACH);
    fs::permissions(dir_ / "mnt", fs::perms::owner_all, fs::perm_options::add);
    fs::remove_all(dir_);
  }
  // a tmpfs of `size` over dir/mnt, where the test may mount (root with CAP_SYS_ADMIN)
  bool mount_tmpfs(const std::string& options) {
    mounted_ = ::mount("tmpfs", (dir_ / "mnt").c_str(), "tmpfs", 0, options.c_str()) == 0;
    return mounted_;
  }

  fs::path dir_;
  bool mounted_ = false;
};

TEST_F(StoreFailure, AFullFileSystemGivesAClearErrorAndNoHalfTrial) {
  const fs::path db = dir_ / "mnt" / "full.db";
  std::string limit;
  if (!mount_tmpfs("size=1m")) {
    // no mount here: the file may not grow past 1 MiB instead (SIGXFSZ ignored, so write fails)
    std::printf("note: cannot mount a tmpfs here (not root?); filling the disk with ulimit -f instead\n");
    limit = "trap \"\" XFSZ; ulimit -f 1024; ";
  }
  const Output o = sh(limit + kHeavyRun + " --db " + db.string());
  EXPECT_EQ(o.status, 3) << o.text;
  EXPECT_NE(o.text.find("error: store " + db.string() + ": cannot "), std::string::npos) << o.text;
  EXPECT_TRUE(o.text.find("database or disk is full") != std::string::npos ||
              o.text.find("disk I/O error") != std::string::npos)
      << o.text;
  EXPECT_NE(o.text.find("rerun to record it"), std::string::npos) << o.text;
  // no half trial: the rows are removed, or (when the disk is too full even for the delete) the
  // trial stays 'running', which the report leaves out and the next run replaces
  EXPECT_EQ(query(db, "PRAGMA integrity_check"), "ok");
  EXPECT_EQ(query(db, "SELECT count(*) FROM trials WHERE status != 'running'"), "0");
  const bool removed = o.text.find("its rows were removed") != std::string::npos;
  EXPECT_EQ(query(db, "SELECT count(*) FROM trials"), removed ? "0" : "1") << o.text;
  std::printf("note: %s\n", removed ? "the partial trial was removed" : "the disk was too full to remove it: left 'running'");

  // room again (a larger file system, or no file-size limit): the same run records the trial once
  if (mounted_) {
    ASSERT_EQ(::mount("tmpfs", (dir_ / "mnt").c_str(), "tmpfs", MS_REMOUNT, "size=64m"), 0);
  }
  const Output again = sh(kHeavyRun + " --db " + db.string());
  EXPECT_EQ(again.status, 0) << again.text;
  EXPECT_EQ(query(db, "SELECT count(*) FROM trials"), "1");
  EXPECT_EQ(query(db, "SELECT status FROM trials"), "finished");
  EXPECT_EQ(query(db, "SELECT count(*) = (SELECT steps FROM trials) FROM team_steps"), "1") << "each step once";
  EXPECT_EQ(query(db, "PRAGMA integrity_check"), "ok");
}

TEST_F(StoreFailure, AReadOnlyDatabaseIsRefusedBeforeTheTrialStartsAndStillReads) {
  const fs::path mnt = dir_ / "mnt";
  const bool on_tmpfs = mount_tmpfs("size=8m");
  const fs::path db = mnt / "ro.db";
  const Output first = sh(std::string(EXPLORA_BINARY) + " run small --set simulation.max_steps=20 --db " + db.string());
  ASSERT_EQ(first.status, 0) << first.text;
  if (on_tmpfs) {
    ASSERT_EQ(::mount("tmpfs", mnt.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, "size=8m"), 0) << "remount read-only";
  } else {
    if (::geteuid() == 0) GTEST_SKIP() << "root without mount: file modes do not stop root, so nothing is read-only here";
    fs::permissions(db, fs::perms::owner_read);
    fs::permissions(mnt, fs::perms::owner_read | fs::perms::owner_exec);
  }
  const Output o = sh(std::string(EXPLORA_BINARY) + " run small --seed 9 --db " + db.string());
  EXPECT_EQ(o.status, 2) << o.text;
  EXPECT_NE(o.text.find("error: " + db.string() + ": is read-only ("), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("record into another --db, or make it writable"), std::string::npos) << o.text;
  EXPECT_EQ(query(db, "SELECT count(*) FROM trials", on_tmpfs), "1");
  EXPECT_EQ(query(db, "PRAGMA integrity_check", on_tmpfs), "ok");
  // readers open it read-only: the summary still works
  const Output summary = sh(std::string(EXPLORA_BINARY) + " summary " + db.string());
  EXPECT_EQ(summary.status, 0) << summary.text;
  EXPECT_NE(summary.text.find("nearest-frontier"), std::string::npos) << summary.text;
}

}  // namespace
