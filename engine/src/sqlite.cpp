#include "sqlite.h"

#include <sqlite3.h>

#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

namespace explora::sqlite {

namespace {

std::string message(sqlite3* db, int code, std::string_view what, std::string_view sql) {
  std::string text = "sqlite: ";
  text += what;
  text += ": ";
  text += db ? sqlite3_errmsg(db) : sqlite3_errstr(code);
  if (!sql.empty()) {
    text += " (in: ";
    text += sql;
    text += ")";
  }
  return text;
}

}  // namespace

// ---- Statement ----

Statement::Statement(sqlite3* db, std::string_view sql) : db_(db), sql_(sql) {
  const int rc = sqlite3_prepare_v3(db_, sql_.data(), static_cast<int>(sql_.size()),
                                    SQLITE_PREPARE_PERSISTENT, &stmt_, nullptr);
  if (rc != SQLITE_OK) {
    sqlite3_finalize(stmt_);
    stmt_ = nullptr;
    throw Error(rc, message(db_, rc, "prepare", sql_));
  }
  // empty SQL (only comments or blanks) gives no statement; nothing could run it
  if (!stmt_) throw Error(SQLITE_MISUSE, message(nullptr, SQLITE_MISUSE, "prepare: empty statement", sql_));
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement::Statement(Statement&& other) noexcept
    : db_(other.db_), stmt_(std::exchange(other.stmt_, nullptr)), sql_(std::move(other.sql_)) {}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(stmt_);
    db_ = other.db_;
    stmt_ = std::exchange(other.stmt_, nullptr);
    sql_ = std::move(other.sql_);
  }
  return *this;
}

void Statement::fail(int code, const char* what) const { throw Error(code, message(db_, code, what, sql_)); }

void Statement::bind(int index, std::int64_t value) {
  const int rc = sqlite3_bind_int64(stmt_, index, value);
  if (rc != SQLITE_OK) fail(rc, "bind");
}

void Statement::bind(int index, double value) {
  const int rc = sqlite3_bind_double(stmt_, index, value);
  if (rc != SQLITE_OK) fail(rc, "bind");
}

void Statement::bind(int index, std::string_view text) {
  const int rc = sqlite3_bind_text64(stmt_, index, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
  if (rc != SQLITE_OK) fail(rc, "bind");
}

void Statement::bind_blob(int index, const void* data, std::size_t size) {
  // a zero-length blob must still be a blob, not NULL: SQLite wants a non-null pointer for that
  static const std::uint8_t kEmpty = 0;
  const int rc = sqlite3_bind_blob64(stmt_, index, size ? data : &kEmpty, size, SQLITE_TRANSIENT);
  if (rc != SQLITE_OK) fail(rc, "bind");
}

void Statement::bind_null(int index) {
  const int rc = sqlite3_bind_null(stmt_, index);
  if (rc != SQLITE_OK) fail(rc, "bind");
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  // read the message before reset, which may replace it
  const std::string text = message(db_, rc, "step", sql_);
  sqlite3_reset(stmt_);
  throw Error(rc, text);
}

void Statement::run() {
  while (step()) {
  }
  sqlite3_reset(stmt_);
}

void Statement::reset() { sqlite3_reset(stmt_); }

void Statement::clear_bindings() { sqlite3_clear_bindings(stmt_); }

int Statement::column_count() const { return sqlite3_column_count(stmt_); }

int Statement::column_type(int column) const { return sqlite3_column_type(stmt_, column); }

const char* Statement::column_name(int column) const { return sqlite3_column_name(stmt_, column); }

bool Statement::column_is_null(int column) const { return column_type(column) == SQLITE_NULL; }

std::int64_t Statement::column_int64(int column) const { return sqlite3_column_int64(stmt_, column); }

double Statement::column_double(int column) const {
  if (column_is_null(column)) return std::numeric_limits<double>::quiet_NaN();
  return sqlite3_column_double(stmt_, column);
}

std::string Statement::column_text(int column) const {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
  if (!text) return {};
  return std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)));
}

std::vector<std::uint8_t> Statement::column_blob(int column) const {
  const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_, column));
  const int size = sqlite3_column_bytes(stmt_, column);
  if (!data || size <= 0) return {};
  return std::vector<std::uint8_t>(data, data + size);
}

std::string_view Statement::column_bytes(int column) const {
  const auto* data = static_cast<const char*>(sqlite3_column_blob(stmt_, column));
  const int size = sqlite3_column_bytes(stmt_, column);
  if (!data || size <= 0) return {};
  return std::string_view(data, static_cast<std::size_t>(size));
}

// ---- Database ----

Database::Database(const std::string& filename, int flags) : filename_(filename) {
  const int rc = sqlite3_open_v2(filename.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string text = message(db_, rc, "open '" + filename + "'", {});
    sqlite3_close_v2(db_);
    db_ = nullptr;
    throw Error(rc, text);
  }
  sqlite3_extended_result_codes(db_, 1);
}

Database::~Database() {
  cache_.clear();  // statements must be finalized before the connection closes
  sqlite3_close_v2(db_);
}

void Database::exec(const std::string& sql) {
  char* error = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error);
  if (rc != SQLITE_OK) {
    std::string text = "sqlite: exec: ";
    text += error ? error : sqlite3_errmsg(db_);
    text += " (in: " + sql + ")";
    sqlite3_free(error);
    throw Error(rc, text);
  }
}

Statement Database::prepare(std::string_view sql) { return Statement(db_, sql); }

Statement& Database::cached(const std::string& sql) {
  auto it = cache_.find(sql);
  if (it == cache_.end()) it = cache_.emplace(sql, std::make_unique<Statement>(db_, sql)).first;
  Statement& statement = *it->second;
  statement.reset();
  statement.clear_bindings();
  return statement;
}

void Database::busy_timeout(int milliseconds) {
  const int rc = sqlite3_busy_timeout(db_, milliseconds);
  if (rc != SQLITE_OK) throw Error(rc, message(db_, rc, "busy_timeout", {}));
}

std::int64_t Database::query_int64(const std::string& sql) {
  Statement statement(db_, sql);
  return statement.step() ? statement.column_int64(0) : 0;
}

int Database::changes() const { return sqlite3_changes(db_); }

bool Database::in_transaction() const { return sqlite3_get_autocommit(db_) == 0; }

// ---- Transaction ----

Transaction::Transaction(Database& db) : db_(db) {
  db_.cached("BEGIN IMMEDIATE").run();
  open_ = true;
}

Transaction::~Transaction() {
  if (!open_) return;
  // a failed statement may already have rolled back; ROLLBACK then reports an error we ignore
  if (db_.in_transaction()) sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::commit() {
  assert(open_);
  db_.cached("COMMIT").run();
  open_ = false;
}

}  // namespace explora::sqlite
