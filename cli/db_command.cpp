// explora db merge OUT SHARD...: copies the completed trials of shard stores into OUT,
// idempotently (a trial already completed in OUT is skipped, never duplicated).
#include <fmt/format.h>

#include <iostream>

#include "commands.h"
#include "explora/store.h"

namespace explora::cli {
namespace {

struct DbOptions {
  std::string out;
  std::vector<std::string> shards;
};

int merge(const DbOptions& o) {
  auto store = Store::open(o.out, OpenMode::kReadWrite);
  Store::MergeCounts total;
  for (const std::string& shard : o.shards) {
    const Store::MergeCounts c = store->merge_from(shard);
    std::cout << fmt::format("{}: {} trials merged, {} already present, {} still running (skipped)\n", shard, c.merged,
                             c.already_present, c.incomplete);
    total.merged += c.merged;
    total.already_present += c.already_present;
    total.incomplete += c.incomplete;
  }
  std::cout << fmt::format("{}: {} trials merged from {} shards, {} already present, {} still running (skipped)\n",
                           o.out, total.merged, o.shards.size(), total.already_present, total.incomplete);
  return 0;
}

}  // namespace

Action add_db_command(CLI::App& app) {
  auto o = std::make_shared<DbOptions>();
  CLI::App* cmd = app.add_subcommand("db", "work on trial databases");
  cmd->require_subcommand(1);
  CLI::App* merge_cmd = cmd->add_subcommand("merge", "merge shard databases into one, idempotently");
  merge_cmd->add_option("out", o->out, "database to merge into (created when absent)")->required();
  merge_cmd->add_option("shards", o->shards, "shard databases")->required();
  return [o, merge_cmd] { return merge_cmd->parsed() ? merge(*o) : 2; };
}

}  // namespace explora::cli
