// The RAII layer over the sqlite3 C API, against a real file on disk.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

// sqlite.h is private to the engine; the test target does not see engine/src
#include "../../engine/src/sqlite.h"

namespace explora::sqlite {
namespace {

class SqliteTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("explora-sqlite-" + std::to_string(::getpid()) + "-" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  std::filesystem::path dir_;
};

constexpr int kCreate = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;

TEST_F(SqliteTest, BindsAndReadsEveryType) {
  Database db(file("a.db"), kCreate);
  db.exec("CREATE TABLE t (i INTEGER, r REAL, s TEXT, b BLOB, n INTEGER) STRICT");
  Statement insert = db.prepare("INSERT INTO t VALUES (?1, ?2, ?3, ?4, ?5)");
  const std::int64_t big = std::numeric_limits<std::int64_t>::min();
  const double tiny = std::nextafter(1.0, 2.0);
  const std::string text("a\0b", 3);  // embedded NUL survives: lengths are passed explicitly
  const std::uint8_t blob[] = {0, 255, 7};
  insert.bind(1, big);
  insert.bind(2, tiny);
  insert.bind(3, std::string_view(text));
  insert.bind_blob(4, blob, sizeof blob);
  insert.bind_null(5);
  insert.run();
  // bindings are kept across reset: the same row again
  insert.run();

  Statement select = db.prepare("SELECT i, r, s, b, n FROM t");
  int rows = 0;
  while (select.step()) {
    ++rows;
    EXPECT_EQ(select.column_int64(0), big);
    EXPECT_EQ(select.column_double(1), tiny);
    EXPECT_EQ(select.column_text(2), text);
    EXPECT_EQ(select.column_blob(3), std::vector<std::uint8_t>(blob, blob + 3));
    EXPECT_TRUE(select.column_is_null(4));
    EXPECT_EQ(select.column_type(1), SQLITE_FLOAT);
    EXPECT_STREQ(select.column_name(2), "s");
  }
  EXPECT_EQ(rows, 2);
}

TEST_F(SqliteTest, NanIsStoredAsNullAndReadAsNan) {
  Database db(file("a.db"), kCreate);
  db.exec("CREATE TABLE t (r REAL)");
  Statement insert = db.prepare("INSERT INTO t VALUES (?1)");
  insert.bind(1, std::numeric_limits<double>::quiet_NaN());
  insert.run();
  Statement select = db.prepare("SELECT r FROM t");
  ASSERT_TRUE(select.step());
  EXPECT_TRUE(select.column_is_null(0));
  EXPECT_TRUE(std::isnan(select.column_double(0)));
}

TEST_F(SqliteTest, CachedStatementIsReusedAndReset) {
  Database db(file("a.db"), kCreate);
  db.exec("CREATE TABLE t (i INTEGER); INSERT INTO t VALUES (1), (2), (3)");
  Statement& first = db.cached("SELECT i FROM t ORDER BY i");
  ASSERT_TRUE(first.step());
  EXPECT_EQ(first.column_int(0), 1);
  // fetched again mid-iteration: the same object, rewound to the first row
  Statement& second = db.cached("SELECT i FROM t ORDER BY i");
  EXPECT_EQ(&first, &second);
  ASSERT_TRUE(second.step());
  EXPECT_EQ(second.column_int(0), 1);
}

TEST_F(SqliteTest, TransactionRollsBackUnlessCommitted) {
  Database db(file("a.db"), kCreate);
  db.exec("CREATE TABLE t (i INTEGER)");
  {
    Transaction txn(db);
    db.exec("INSERT INTO t VALUES (1)");
    EXPECT_TRUE(db.in_transaction());
  }
  EXPECT_FALSE(db.in_transaction());
  EXPECT_EQ(db.query_int64("SELECT count(*) FROM t"), 0);
  {
    Transaction txn(db);
    db.exec("INSERT INTO t VALUES (2)");
    txn.commit();
  }
  EXPECT_EQ(db.query_int64("SELECT count(*) FROM t"), 1);
  // committed data is in the file: a second connection sees it
  Database other(file("a.db"), SQLITE_OPEN_READONLY);
  EXPECT_EQ(other.query_int64("SELECT sum(i) FROM t"), 2);
}

TEST_F(SqliteTest, ErrorsCarryCodeMessageAndSql) {
  Database db(file("a.db"), kCreate);
  db.exec("CREATE TABLE t (i INTEGER PRIMARY KEY)");
  try {
    db.prepare("SELECT nope FROM t");
    FAIL() << "prepare of a bad column did not throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.code() & 0xff, SQLITE_ERROR);
    EXPECT_NE(std::string(e.what()).find("no such column"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("SELECT nope FROM t"), std::string::npos) << e.what();
  }
  Statement insert = db.prepare("INSERT INTO t VALUES (?1)");
  insert.bind(1, 5);
  insert.run();
  try {
    insert.run();  // the same key again
    FAIL() << "duplicate key did not throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.code() & 0xff, SQLITE_CONSTRAINT);
  }
  // the failed statement was reset and can be used again
  insert.bind(1, 6);
  insert.run();
  EXPECT_EQ(db.query_int64("SELECT count(*) FROM t"), 2);
  EXPECT_THROW(db.exec("INSERT INTO missing VALUES (1)"), Error);
}

TEST_F(SqliteTest, OpeningAMissingFileReadOnlyThrows) {
  try {
    Database db(file("missing.db"), SQLITE_OPEN_READONLY);
    FAIL() << "opened a missing file";
  } catch (const Error& e) {
    EXPECT_EQ(e.code() & 0xff, SQLITE_CANTOPEN);
    EXPECT_NE(std::string(e.what()).find("missing.db"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace explora::sqlite
