// The warning shown when a command reads back a trial that another build recorded: the trial id
// covers the inputs, not the code, so that result may not be what this build would give.
#include <cstdio>
#include <string>

#include "commands.h"
#include "explora/store.h"
#include "explora/version.h"

namespace explora::cli {

void warn_if_recorded_by_another_build(const std::string& trial_id, const std::string& recorded_by, const std::string& db) {
  const std::string here = code_version();
  if (recorded_by == here) return;
  std::fprintf(stderr,
               "warning: trial %s in %s was recorded by explora %s, not by this build (%s); showing the recorded "
               "result (use a new --db to run it with this build)\n",
               trial_id.c_str(), db.c_str(), recorded_by.c_str(), here.c_str());
}

void warn_if_recorded_by_another_build(const StoredTrial& stored, const std::string& db) {
  warn_if_recorded_by_another_build(stored.trial_id, stored.code_version, db);
}

}  // namespace explora::cli
