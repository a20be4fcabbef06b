// explora view DB --trial ID -o DIR [--every K] [--style default|lecture]: one offline page,
// DIR/index.html, to replay a recorded trial in a browser (docs/viewer.md). Reads the database only.
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "commands.h"
#include "explora/render/viewer_page.h"
#include "explora/store.h"

namespace explora::cli {

Action add_view_command(CLI::App& app) {
  struct Options {
    std::string db, trial, out_dir, style = "default";
    int every = 1;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("view", "write an offline HTML page that replays a recorded trial (read-only)");
  cmd->add_option("db", o->db, "SQLite database of recorded trials")->required()->check(CLI::ExistingFile);
  cmd->add_option("--trial", o->trial, "trial id (explora summary lists them)")->required();
  cmd->add_option("-o,--out", o->out_dir, "directory for index.html")->required();
  cmd->add_option("--every", o->every, "keep every K-th recorded step (and the last); the page says so")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--style", o->style, "default or lecture (the renderer's palettes)")->capture_default_str();
  return [o] {
    render::ViewerPageOptions options;
    options.data.every = o->every;
    options.style = render::style_by_name(o->style, "--style");
    const auto store = Store::open(o->db, OpenMode::kReadOnly);
    const render::ViewerPageInfo info = render::write_viewer_page(*store, o->trial, o->out_dir, options);
    std::cout << fmt::format("{} ({:.2f} MB, {} of {} recorded steps)\n", info.path, info.bytes / 1e6, info.steps_kept,
                             info.steps_recorded);
    return 0;
  };
}

}  // namespace explora::cli
