// explora report DB... -o DIR [--baseline DB] [--title TEXT] [--no-pictures] [--no-video] [--no-viewer]:
// a comparison report of recorded trials as DIR/index.html (with its assets), DIR/report.pdf and
// DIR/report.json. Reads the databases only.
#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <memory>

#include "commands.h"
#include "explora/report/report.h"

namespace explora::cli {

Action add_report_command(CLI::App& app) {
  struct Options {
    report::ReportOptions report;
    std::string out_dir;
    bool no_pictures = false, no_video = false, no_viewer = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("report", "write a comparison report (HTML, PDF, JSON) of recorded trials (read-only)");
  cmd->add_option("db", o->report.databases, "SQLite databases of recorded trials")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", o->out_dir, "directory for index.html, report.pdf, report.json and their assets")->required();
  cmd->add_option("--baseline", o->report.baseline, "an earlier campaign's database: flag what changed beyond its 95% CI")
      ->check(CLI::ExistingFile);
  cmd->add_option("--title", o->report.title, "title of the report")->capture_default_str();
  cmd->add_flag("--no-pictures", o->no_pictures, "no final-map thumbnails (and no video)");
  cmd->add_flag("--no-video", o->no_video, "no video of the representative trial");
  cmd->add_flag("--no-viewer", o->no_viewer, "no viewer pages of the representative trials (viewer/ID/index.html)");
  return [o] {
    report::Report r = report::build_report(o->report);
    report::PictureOptions pictures;
    pictures.thumbnails = !o->no_pictures;
    pictures.video = !o->no_pictures && !o->no_video;
    pictures.viewer = !o->no_viewer;
    const report::ReportFiles files = report::write_report(r, o->out_dir, pictures);
    std::cout << fmt::format("{}/{}\n{}/{} ({} pages)\n{}/{}\n", o->out_dir, files.html, o->out_dir, files.pdf, r.pdf_pages.size(),
                             o->out_dir, files.json);
    const auto viewers = std::count_if(r.pictures.begin(), r.pictures.end(), [](const auto& p) { return !p.viewer.empty(); });
    std::cout << fmt::format("{} trials, {} groups, {} comparisons ({} clear), {} charts, {} pictures, {} viewer pages{}\n",
                             r.data.trials.size(), r.groups.size(), r.comparisons.size(),
                             std::count_if(r.comparisons.begin(), r.comparisons.end(), [](const auto& c) { return c.significant; }),
                             r.figures.size(), files.assets.size() - r.figures.size() - viewers, viewers,
                             r.baseline_data ? fmt::format(", {} changed against the baseline", r.baseline.changed_count()) : "");
    return 0;
  };
}

}  // namespace explora::cli
