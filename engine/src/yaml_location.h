// Where a YAML node sits in its file, and its text as an error message quotes it; shared by the
// readers of the configuration and of campaign files.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "explora/error.h"

namespace explora {

/// The node's line and column (1-based) in `source`; 0, 0 where the node has no mark.
inline SourceLocation location_of(const YAML::Node& node, const std::string& source) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return {source, 0, 0};
  return {source, mark.line + 1, mark.column + 1};
}

/// The node written in flow style, as an error quotes a value.
inline std::string yaml_text(const YAML::Node& node) {
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

}  // namespace explora
