// SQL run on a database file behind the Store's back: how the tests make what an older build, a
// newer schema or a partial copy would have left.
#pragma once

#include <sqlite3.h>

#include <string>

namespace explora::testing {

/// Opens `path`, runs `sql` (one or more statements) and closes it; SQLITE_OK when all went well.
inline int execute_sql(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  int rc = sqlite3_open(path.c_str(), &db);
  if (rc == SQLITE_OK) rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr);
  sqlite3_close(db);
  return rc;
}

}  // namespace explora::testing
