// explora export DB --trial ID --format ros-map|tum|csv|g2o -o DIR
#include <iostream>

#include "commands.h"
#include "explora/export.h"
#include "explora/store.h"

namespace explora::cli {

Action add_export_command(CLI::App& app) {
  struct Options {
    std::string db;
    std::string trial;
    std::string format;
    std::string out;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("export", "write a stored trial as ROS maps, TUM trajectories, CSV or g2o");
  cmd->add_option("db", o->db, "explora database")->required();
  cmd->add_option("--trial", o->trial, "trial id")->required();
  cmd->add_option("--format", o->format, "ros-map | tum | csv | g2o")->required()->check(CLI::IsMember(kExportFormats));
  cmd->add_option("-o,--output", o->out, "output directory (created)")->required();
  return [o] {
    const auto store = Store::open(o->db, OpenMode::kReadOnly);
    for (const std::string& file : export_trial(*store, o->trial, o->format, o->out)) std::cout << file << "\n";
    return 0;
  };
}

}  // namespace explora::cli
