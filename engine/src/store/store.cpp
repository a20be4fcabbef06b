// Opening a store: creating the schema in a new file, refusing what is not an explora store of
// this schema version, and saying why a store cannot be written.
#include "explora/store.h"

#include <sqlite3.h>
#include <unistd.h>

#include <cassert>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>

#include "store_internal.h"

namespace explora {

using namespace store_internal;

namespace {

struct Probe {
  std::int64_t application_id = 0;
  std::int64_t user_version = 0;
  std::int64_t objects = 0;  // tables, indices, ... in sqlite_schema
};

Probe probe(sqlite::Database& db) {
  Probe p;
  p.application_id = db.query_int64("PRAGMA application_id");
  p.user_version = db.query_int64("PRAGMA user_version");
  p.objects = db.query_int64("SELECT count(*) FROM sqlite_schema");
  return p;
}

bool is_empty(const Probe& p) { return p.application_id == 0 && p.user_version == 0 && p.objects == 0; }

// What the file system says against writing a store (a read-only mount, file modes), or empty:
// SQLite reports these only as "unable to open" or, later, "readonly database".
std::string unwritable_reason(const std::string& path) {
  const std::filesystem::path file(path);
  const std::filesystem::path dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  if (::access(path.c_str(), F_OK) == 0 && ::access(path.c_str(), W_OK) != 0) return std::strerror(errno);
  if (::access(dir.c_str(), W_OK) != 0) return std::strerror(errno);
  return {};
}

InputError read_only_store(const SourceLocation& where, const std::string& reason) {
  return InputError(where, fmt::format("is read-only ({}: the file, its directory or its file system cannot be "
                                       "written); record into another --db, or make it writable",
                                       reason));
}

}  // namespace

std::unique_ptr<Store> Store::open(const std::string& path, OpenMode mode) {
  const SourceLocation where{path, 0, 0};
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->mode = mode;
  const bool writable = mode == OpenMode::kReadWrite;
  const int flags = writable ? (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) : SQLITE_OPEN_READONLY;
  try {
    impl->db = std::make_unique<sqlite::Database>(path, flags);
  } catch (const sqlite::Error& e) {
    if (writable)
      if (const std::string reason = unwritable_reason(path); !reason.empty()) throw read_only_store(where, reason);
    throw InputError(where, fmt::format("cannot open the store: {}", e.what()));
  }
  impl->db->busy_timeout(kBusyTimeoutMs);

  Probe p;
  try {
    p = probe(*impl->db);
  } catch (const sqlite::Error& e) {
    const int primary = e.code() & 0xff;
    if (primary == SQLITE_NOTADB) throw InputError(where, "is not a SQLite database (so not an explora store)");
    if (writable) {
      if (const std::string reason = unwritable_reason(path); !reason.empty()) throw read_only_store(where, reason);
      throw InputError(where, fmt::format("cannot read the store: {}", e.what()));
    }
    // a read-only WAL file whose -shm cannot be created (read-only directory, say): open it as
    // immutable, which skips locking and the WAL (a checkpointed store loses nothing)
    try {
      impl->db = std::make_unique<sqlite::Database>(file_uri(path, "?immutable=1"),
                                                    SQLITE_OPEN_READONLY | SQLITE_OPEN_URI);
      p = probe(*impl->db);
    } catch (const sqlite::Error&) {
      throw InputError(where, fmt::format("cannot read the store: {}", e.what()));
    }
  }

  try {
    if (is_empty(p) && writable) {
      // WAL cannot be switched inside a transaction; a network file system may refuse it, and
      // then the default rollback journal stays (docs/schema.md: keep stores on local disk)
      impl->db->exec("PRAGMA journal_mode = WAL");
      sqlite::Transaction txn(*impl->db);
      // another process may have created it meanwhile
      if (is_empty(probe(*impl->db))) {
        impl->db->exec(kSchemaSql);
        impl->db->exec(fmt::format("PRAGMA application_id = {}; PRAGMA user_version = {}", kStoreApplicationId,
                                   kStoreSchemaVersion));
      }
      txn.commit();
      p = probe(*impl->db);
    }
  } catch (const sqlite::Error& e) {
    throw InputError(where, fmt::format("cannot create the store: {}", e.what()));
  }

  if (is_empty(p)) throw InputError(where, "is an empty file, not an explora store");
  if (p.application_id != kStoreApplicationId)
    throw InputError(where, fmt::format("is not an explora store (application_id 0x{:08x}, expected 0x{:08x})",
                                        static_cast<std::uint32_t>(p.application_id),
                                        static_cast<std::uint32_t>(kStoreApplicationId)));
  if (p.user_version > kStoreSchemaVersion)
    throw InputError(where, fmt::format("was written by a newer explora (schema {}); this build reads schema {}",
                                        p.user_version, kStoreSchemaVersion));
  if (p.user_version != kStoreSchemaVersion)
    throw InputError(where, fmt::format("has an unknown schema version {}; this build reads schema {}",
                                        p.user_version, kStoreSchemaVersion));

  // SQLite opens a file it may not write read-only without a word; recording would then fail
  // at the first trial, so say it now
  if (writable && sqlite3_db_readonly(impl->db->handle(), "main") == 1) {
    const std::string reason = unwritable_reason(path);
    throw read_only_store(where, reason.empty() ? "SQLite opened it read-only" : reason);
  }
  impl->db->exec("PRAGMA foreign_keys = ON");
  if (writable) impl->db->exec("PRAGMA synchronous = NORMAL");
  return std::unique_ptr<Store>(new Store(std::move(impl)));
}

Store::Store(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Store::~Store() { assert(!impl_->recorder_active && "a recorder outlives its Store"); }

const std::string& Store::path() const { return impl_->path; }

std::unique_ptr<TrialRecorder> Store::make_recorder() {
  assert(impl_->mode == OpenMode::kReadWrite && "recording needs a store opened read-write");
  return make_store_recorder(*impl_->db, impl_->path, impl_->recorder_active);
}

bool Store::has_completed_trial(const std::string& trial_id) const {
  sqlite::Statement& s =
      impl_->db->cached("SELECT 1 FROM trials WHERE trial_id = ?1 AND status IN ('finished', 'failed')");
  s.bind(1, trial_id);
  const bool found = s.step();
  s.reset();
  return found;
}

}  // namespace explora
