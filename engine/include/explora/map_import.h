// The original tool's `.map` scenario files (reference section 8) turned into explora scenario
// YAML: walls, landmarks, start poses, and the robot, odometry, camera and laser settings as the
// scenario's `defaults:` (docs/maps.md lists the key mapping).
#pragma once

#include <string>
#include <vector>

namespace explora {

struct MapImport {
  std::string yaml;                   // a scenario file's text, ready for parse_scenario
  std::vector<std::string> warnings;  // "FILE:LINE: ..." for keys ignored and lines beyond a count
};

/// Converts `.map` text; `path_for_errors` names it in messages and gives the scenario its name
/// (the file's stem). Throws InputError "FILE:LINE:COLUMN: key 'K' = 'V': RULE" on bad input.
MapImport import_map_text(const std::string& text, const std::string& path_for_errors);

/// Reads and converts a `.map` file.
MapImport import_map_file(const std::string& path);

}  // namespace explora
