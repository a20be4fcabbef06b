// The Slurm executor: it only writes scripts. Each array task runs one shard into its own
// store; a dependent job merges the shards and writes the report. The engine never talks to the
// scheduler.
#include <cassert>
#include <cctype>
#include <fmt/format.h>

#include "explora/campaign.h"

namespace explora {
namespace {

// single quotes keep every byte but the quote itself, which is closed, escaped and reopened
std::string quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// job names and log names stay plain
std::string plain(const std::string& s) {
  std::string out;
  for (const char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  return out.empty() ? "campaign" : out;
}

}  // namespace

SlurmScripts make_slurm_scripts(const SlurmOptions& o) {
  assert(o.tasks >= 1 && o.cpus_per_task >= 1);
  const std::string name = plain(o.job_name);
  const std::string dir = quote(o.out_dir);
  SlurmScripts s;
  const std::string throttle = o.max_parallel > 0 ? fmt::format("%{}", o.max_parallel) : "";
  s.array_sbatch = fmt::format(
      "#!/bin/bash\n"
      "# explora campaign {name}: array task i runs shard i/{tasks} into shard-i.db (written by explora campaign slurm)\n"
      "#SBATCH --job-name=explora-{name}\n"
      "#SBATCH --array=0-{last}{throttle}\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --cpus-per-task={cpus}\n"
      "#SBATCH --output={logs}/shard-%a.out\n"
      "set -euo pipefail\n"
      "EXPLORA={exe}\n"
      "DIR={dir}\n"
      "# a rerun of a task skips the trials its shard already holds\n"
      "exec \"$EXPLORA\" campaign run {campaign} --shard \"$SLURM_ARRAY_TASK_ID/{tasks}\" "
      "--db \"$DIR/shard-$SLURM_ARRAY_TASK_ID.db\" --jobs \"${{SLURM_CPUS_PER_TASK:-{cpus}}}\"\n",
      fmt::arg("name", name), fmt::arg("tasks", o.tasks), fmt::arg("last", o.tasks - 1), fmt::arg("throttle", throttle),
      fmt::arg("cpus", o.cpus_per_task), fmt::arg("logs", o.out_dir + "/logs"), fmt::arg("exe", quote(o.explora_binary)),
      fmt::arg("dir", dir), fmt::arg("campaign", quote(o.campaign_file)));
  s.merge_sbatch = fmt::format(
      "#!/bin/bash\n"
      "# explora campaign {name}: merges the {tasks} shards into campaign.db, then writes the report\n"
      "# (submitted by submit.sh with --dependency=afterok:<array job>)\n"
      "#SBATCH --job-name=explora-{name}-merge\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --output={logs}/merge.out\n"
      "set -euo pipefail\n"
      "EXPLORA={exe}\n"
      "DIR={dir}\n"
      "shards=()\n"
      "for i in $(seq 0 {last}); do shards+=(\"$DIR/shard-$i.db\"); done\n"
      "\"$EXPLORA\" db merge \"$DIR/campaign.db\" \"${{shards[@]}}\"\n"
      "if \"$EXPLORA\" report --help >/dev/null 2>&1; then\n"
      "  \"$EXPLORA\" report \"$DIR/campaign.db\" -o \"$DIR/report\"\n"
      "else\n"
      "  echo \"this explora has no report command: report skipped\"\n"
      "fi\n",
      fmt::arg("name", name), fmt::arg("tasks", o.tasks), fmt::arg("last", o.tasks - 1),
      fmt::arg("logs", o.out_dir + "/logs"), fmt::arg("exe", quote(o.explora_binary)), fmt::arg("dir", dir));
  s.submit_sh = fmt::format(
      "#!/bin/bash\n"
      "# submits the shard array, then the merge job to run after every task succeeded\n"
      "set -euo pipefail\n"
      "DIR={dir}\n"
      "mkdir -p \"$DIR/logs\"\n"
      "array=$(sbatch --parsable \"$DIR/array.sbatch\")\n"
      "array=${{array%%;*}}\n"
      "merge=$(sbatch --parsable --dependency=afterok:\"$array\" \"$DIR/merge.sbatch\")\n"
      "merge=${{merge%%;*}}\n"
      "echo \"array_job=$array merge_job=$merge\"\n",
      fmt::arg("dir", dir));
  return s;
}

}  // namespace explora
