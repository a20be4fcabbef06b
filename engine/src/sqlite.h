// A small RAII layer over the sqlite3 C API (private to the engine): a connection, prepared
// statements and IMMEDIATE transactions. Every failure throws sqlite::Error carrying the result
// code, sqlite3_errmsg and the SQL that failed. One connection serves one thread.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace explora::sqlite {

/// A failed sqlite3 call; code() is the (extended) result code, e.g. SQLITE_NOTADB.
class Error : public std::runtime_error {
 public:
  Error(int code, const std::string& message) : std::runtime_error(message), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

/// A prepared statement; finalized in the destructor. Bind indices are 1-based, column indices
/// 0-based, as in the C API.
class Statement {
 public:
  Statement(sqlite3* db, std::string_view sql);
  ~Statement();
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // values are copied by SQLite (SQLITE_TRANSIENT), so temporaries are safe
  void bind(int index, std::int64_t value);
  void bind(int index, int value) { bind(index, static_cast<std::int64_t>(value)); }
  void bind(int index, double value);  // NaN is stored as NULL (SQLite's rule)
  void bind(int index, std::string_view text);
  void bind(int index, const char* text) { bind(index, std::string_view(text)); }
  void bind_blob(int index, const void* data, std::size_t size);
  void bind_null(int index);

  /// Runs one step: true when a row is ready, false when done. On error the statement is reset
  /// (so it can be reused) and Error is thrown.
  bool step();
  /// Runs a statement that returns no rows (step until done), then resets it.
  void run();
  /// Rewinds to run again; bindings are kept (clear_bindings() drops them).
  void reset();
  void clear_bindings();

  int column_count() const;
  int column_type(int column) const;  // SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, SQLITE_BLOB, SQLITE_NULL
  const char* column_name(int column) const;
  bool column_is_null(int column) const;
  std::int64_t column_int64(int column) const;
  int column_int(int column) const { return static_cast<int>(column_int64(column)); }
  double column_double(int column) const;  // NULL reads as NaN
  std::string column_text(int column) const;  // NULL reads as ""
  std::vector<std::uint8_t> column_blob(int column) const;
  /// Bytes of a BLOB or TEXT column without copying; valid until the next step/reset.
  std::string_view column_bytes(int column) const;

  const std::string& sql() const { return sql_; }
  sqlite3_stmt* handle() const { return stmt_; }

 private:
  [[noreturn]] void fail(int code, const char* what) const;

  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
  std::string sql_;
};

/// A connection; closed in the destructor (cached statements are finalized first).
class Database {
 public:
  /// Opens `filename` with sqlite3_open_v2 flags (SQLITE_OPEN_READONLY, SQLITE_OPEN_READWRITE |
  /// SQLITE_OPEN_CREATE, SQLITE_OPEN_URI ...). Extended result codes are switched on.
  Database(const std::string& filename, int flags);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  /// Runs one or more statements that return no rows.
  void exec(const std::string& sql);
  Statement prepare(std::string_view sql);
  /// A prepared statement kept for the life of the connection, reset and with bindings cleared:
  /// the same SQL text gives the same statement, so hot paths pay no parsing.
  Statement& cached(const std::string& sql);
  /// How long a locked database is retried before SQLITE_BUSY, in milliseconds.
  void busy_timeout(int milliseconds);
  /// Runs `sql` and returns the first column of its first row as an integer (0 when no row).
  std::int64_t query_int64(const std::string& sql);
  int changes() const;
  bool in_transaction() const;

  sqlite3* handle() const { return db_; }
  const std::string& filename() const { return filename_; }

 private:
  sqlite3* db_ = nullptr;
  std::string filename_;
  std::map<std::string, std::unique_ptr<Statement>, std::less<>> cache_;
};

/// BEGIN IMMEDIATE on construction (takes the write lock at once, so a busy database waits here
/// rather than failing half-way); COMMIT on commit(); ROLLBACK in the destructor otherwise.
class Transaction {
 public:
  explicit Transaction(Database& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;

  void commit();

 private:
  Database& db_;
  bool open_ = false;
};

}  // namespace explora::sqlite
