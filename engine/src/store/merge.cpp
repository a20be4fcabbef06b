// Merging campaign shards: every completed trial of another store that this one lacks.
#include <filesystem>
#include <fmt/format.h>

#include "store_internal.h"

namespace explora {

using namespace store_internal;

Store::MergeCounts Store::merge_from(const std::string& shard_path) {
  assert(impl_->mode == OpenMode::kReadWrite && "merging needs a store opened read-write");
  assert(!impl_->recorder_active && "merging while recording");
  const SourceLocation where{shard_path, 0, 0};
  std::error_code ec;
  if (std::filesystem::equivalent(shard_path, impl_->path, ec))
    throw InputError(where, "is the store being merged into; a store cannot be merged into itself");
  // the checks of open(): an explora store of this schema version, else InputError naming it
  Store::open(shard_path, OpenMode::kReadOnly);

  sqlite::Database& db = *impl_->db;
  {
    sqlite::Statement attach = db.prepare("ATTACH DATABASE ?1 AS shard");
    attach.bind(1, shard_path);
    try {
      attach.run();
    } catch (const sqlite::Error& e) {
      throw InputError(where, fmt::format("cannot attach the shard: {}", e.what()));
    }
  }
  // detached after the transaction below has committed or rolled back
  struct Detach {
    sqlite::Database& db;
    ~Detach() {
      try {
        db.exec("DETACH DATABASE shard");
      } catch (const sqlite::Error&) {
      }
    }
  } detach{db};
  // checked again on the attached file itself: it is the one being read
  const std::int64_t version = db.query_int64("PRAGMA shard.user_version");
  if (db.query_int64("PRAGMA shard.application_id") != kStoreApplicationId || version != kStoreSchemaVersion)
    throw InputError(where, fmt::format("has schema version {}; this build merges schema {} only", version,
                                        kStoreSchemaVersion));

  MergeCounts counts;
  sqlite::Transaction txn(db);
  counts.incomplete = static_cast<int>(db.query_int64("SELECT count(*) FROM shard.trials WHERE status = 'running'"));
  counts.already_present = static_cast<int>(db.query_int64(
      "SELECT count(*) FROM shard.trials AS s JOIN main.trials AS m USING (trial_id) "
      "WHERE s.status IN ('finished', 'failed') AND m.status IN ('finished', 'failed')"));
  db.exec("DROP TABLE IF EXISTS temp.merge_ids; CREATE TEMP TABLE merge_ids (trial_id TEXT PRIMARY KEY)");
  db.exec("INSERT INTO temp.merge_ids SELECT trial_id FROM shard.trials WHERE status IN ('finished', 'failed') "
          "AND trial_id NOT IN (SELECT trial_id FROM main.trials WHERE status IN ('finished', 'failed'))");
  counts.merged = db.changes();
  try {
    // a trial left 'running' here gives way to the shard's completed one
    for (const char* table : kTrialTables)
      db.exec(fmt::format("DELETE FROM main.{} WHERE trial_id IN (SELECT trial_id FROM temp.merge_ids)", table));
    // parents first (foreign keys); columns by name, as this build's tables have them
    for (auto it = std::rbegin(kTrialTables); it != std::rend(kTrialTables); ++it) {
      sqlite::Statement info = db.prepare("SELECT name FROM pragma_table_info(?1, 'main') ORDER BY cid");
      info.bind(1, *it);
      std::string columns;
      while (info.step()) columns += (columns.empty() ? "" : ", ") + info.column_text(0);
      db.exec(fmt::format("INSERT INTO main.{0} ({1}) SELECT {1} FROM shard.{0} "
                          "WHERE trial_id IN (SELECT trial_id FROM temp.merge_ids)",
                          *it, columns));
    }
  } catch (const sqlite::Error& e) {
    throw InputError(where, fmt::format("its rows do not fit this store: {}", e.what()));
  }
  db.exec("DROP TABLE temp.merge_ids");
  txn.commit();
  return counts;
}

}  // namespace explora
