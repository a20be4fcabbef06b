// One field list, four uses: YAML loading, `--set` overrides (built as a YAML tree and loaded the
// same way), the JSON stored with each trial, and the field table of `explora list`.
#include "explora/config.h"

#include "explora/scenario.h"
#include "yaml_location.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <type_traits>

namespace explora {
namespace {

std::string join_path(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

// loads every visited field present in a YAML map, refusing unknown keys and wrong types
class YamlLoader {
 public:
  YamlLoader(YAML::Node node, std::string source, std::string prefix, ConfigProvenance* provenance)
      : node_(std::move(node)), source_(std::move(source)), prefix_(std::move(prefix)), provenance_(provenance) {}

  template <class T> void field(const char* name, T& value, const char*, const char*) {
    const YAML::Node child = node_[name];
    seen_.push_back(name);
    if (!child.IsDefined()) return;
    const std::string path = join_path(prefix_, name);
    convert(child, path, value);
    if (provenance_) (*provenance_)[path] = location_of(child, source_);
  }

  template <class S> void section(const char* name, S& sub) {
    const YAML::Node child = node_[name];
    seen_.push_back(name);
    if (!child.IsDefined() || child.IsNull()) return;
    const std::string path = join_path(prefix_, name);
    if (!child.IsMap()) throw InputError(location_of(child, source_), path, yaml_text(child), "must be a mapping of fields");
    YamlLoader loader(child, source_, path, provenance_);
    sub.visit(loader);
    loader.refuse_unknown_keys();
  }

  void refuse_unknown_keys() const {
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string key = it->first.Scalar();
      bool known = false;
      for (const auto& s : seen_) known = known || s == key;
      if (!known) {
        std::string fields;
        for (const auto& s : seen_) fields += (fields.empty() ? "" : ", ") + s;
        throw InputError(location_of(it->first, source_), join_path(prefix_, key), yaml_text(it->second),
                         "unknown key; known keys here: " + fields);
      }
    }
  }

 private:
  [[noreturn]] void bad(const YAML::Node& node, const std::string& path, const std::string& rule) const {
    throw InputError(location_of(node, source_), path, yaml_text(node), rule);
  }

  void convert(const YAML::Node& node, const std::string& path, double& out) const {
    if (!node.IsScalar()) bad(node, path, "must be a number");
    try {
      out = node.as<double>();
    } catch (const YAML::Exception&) {
      bad(node, path, "must be a number");
    }
    if (!std::isfinite(out)) bad(node, path, "must be a finite number");
  }
  void convert(const YAML::Node& node, const std::string& path, int& out) const {
    if (!node.IsScalar()) bad(node, path, "must be an integer");
    try {
      const long long v = node.as<long long>();
      if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) bad(node, path, "integer out of range");
      out = static_cast<int>(v);
    } catch (const YAML::Exception&) {
      bad(node, path, "must be an integer");
    }
  }
  void convert(const YAML::Node& node, const std::string& path, std::uint64_t& out) const {
    if (!node.IsScalar() || node.Scalar().empty() || node.Scalar()[0] == '-') bad(node, path, "must be a non-negative integer");
    try {
      out = node.as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      bad(node, path, "must be a non-negative integer");
    }
  }
  void convert(const YAML::Node& node, const std::string& path, bool& out) const {
    if (!node.IsScalar()) bad(node, path, "must be true or false");
    try {
      out = node.as<bool>();
    } catch (const YAML::Exception&) {
      bad(node, path, "must be true or false");
    }
  }
  void convert(const YAML::Node& node, const std::string& path, std::string& out) const {
    if (!node.IsScalar()) bad(node, path, "must be a string");
    out = node.Scalar();
  }
  void convert(const YAML::Node& node, const std::string& path, std::vector<double>& out) const {
    if (!node.IsSequence()) bad(node, path, "must be a list of numbers");
    std::vector<double> values;
    for (std::size_t i = 0; i < node.size(); ++i) {
      double v = 0;
      convert(node[i], path + "[" + std::to_string(i) + "]", v);
      values.push_back(v);
    }
    out = std::move(values);
  }

  YAML::Node node_;
  std::string source_;
  std::string prefix_;
  ConfigProvenance* provenance_;
  std::vector<std::string> seen_;
};

class JsonWriter {
 public:
  explicit JsonWriter(nlohmann::ordered_json& out) : out_(out) {}
  template <class T> void field(const char* name, T& value, const char*, const char*) { out_[name] = value; }
  template <class S> void section(const char* name, S& sub) {
    nlohmann::ordered_json child = nlohmann::ordered_json::object();
    JsonWriter writer(child);
    sub.visit(writer);
    out_[name] = std::move(child);
  }

 private:
  nlohmann::ordered_json& out_;
};

class Describer {
 public:
  Describer(std::vector<ConfigFieldInfo>& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}
  template <class T> void field(const char* name, T& value, const char* unit, const char* doc) {
    out_.push_back({join_path(prefix_, name), type_name(value), text(value), unit, doc});
  }
  template <class S> void section(const char* name, S& sub) {
    Describer d(out_, join_path(prefix_, name));
    sub.visit(d);
  }

 private:
  static std::string type_name(const bool&) { return "bool"; }
  static std::string type_name(const int&) { return "int"; }
  static std::string type_name(const std::uint64_t&) { return "uint"; }
  static std::string type_name(const double&) { return "double"; }
  static std::string type_name(const std::string&) { return "string"; }
  static std::string type_name(const std::vector<double>&) { return "list"; }
  template <class T> static std::string text(const T& v) {
    if constexpr (std::is_same_v<T, std::vector<double>>) {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Validator::str(v[i]);
      return s + "]";
    } else if constexpr (std::is_same_v<T, bool>) {
      return v ? "true" : "false";
    } else {
      return Validator::str(v);
    }
  }
  std::vector<ConfigFieldInfo>& out_;
  std::string prefix_;
};

YAML::Node parse_yaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError({source, e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg);
  }
}

}  // namespace

void SimulationConfig::validate(Validator& check) const {
  check.gt("dt", dt, 0.0);
  check.le("dt", dt, 10.0);
  check.ge("max_steps", max_steps, 0);
  check.gt("step_cap_s_per_m2", step_cap_s_per_m2, 0.0);
  check.gt("stuck_time", stuck_time, 0.0);
  check.ge("stuck_distance", stuck_distance, 0.0);
}

int SimulationConfig::step_cap(double reachable_m2) const {
  if (max_steps > 0) return max_steps;
  // a whole floor takes longer than a bundled world: the cap grows with what there is to explore
  constexpr int kLeast = 20000;
  const double steps = std::ceil(step_cap_s_per_m2 * std::max(0.0, reachable_m2) / dt);
  return steps >= static_cast<double>(std::numeric_limits<int>::max()) ? std::numeric_limits<int>::max()
                                                                        : std::max(kLeast, static_cast<int>(steps));
}

void RecordingConfig::validate(Validator& check) const { check.ge("grid_every", grid_every, 0); }

void TrialConfig::validate(Validator& check) const {
  check.in_range("robots", robots, 1, 64);
  auto sim = check.nested("simulation");
  simulation.validate(sim);
  auto r = check.nested("robot");
  robot.validate(r);
  auto o = check.nested("odometry");
  odometry.validate(o);
  auto l = check.nested("laser");
  laser.validate(l);
  auto c = check.nested("camera");
  camera.validate(c);
  auto ap = check.nested("appearance");
  appearance.validate(ap);
  auto g = check.nested("grid");
  grid.validate(g);
  auto p = check.nested("planner");
  planner.validate(p);
  auto ct = check.nested("controller");
  controller.validate(ct);
  auto s = check.nested("slam");
  slam.validate(s);
  auto cm = check.nested("comms");
  comms.validate(cm);
  auto rec = check.nested("recording");
  recording.validate(rec);
}

void apply_config_yaml(TrialConfig& config, const std::string& yaml_text, const std::string& source_name,
                       ConfigProvenance* provenance) {
  try {
    const YAML::Node root = parse_yaml(yaml_text, source_name);
    if (!root.IsDefined() || root.IsNull()) return;  // an empty file changes nothing
    if (!root.IsMap()) throw InputError(location_of(root, source_name), "", yaml_text, "a configuration must be a mapping of fields");
    YamlLoader loader(root, source_name, "", provenance);
    config.visit(loader);
    loader.refuse_unknown_keys();
  } catch (const YAML::Exception& e) {
    // anything yaml-cpp throws past the parser (bad conversions) still names the place
    throw InputError({source_name, e.mark.line + 1, e.mark.column + 1}, "YAML: " + e.msg);
  }
}

void apply_scenario_defaults(TrialConfig& config, const Scenario& scenario) {
  if (scenario.defaults_yaml.empty()) return;
  apply_config_yaml(config, scenario.defaults_yaml, scenario.source_path + " (defaults)");
}

void apply_config_override(TrialConfig& config, const std::string& assignment, ConfigProvenance* provenance) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError({"--set", 0, 0}, assignment, "", "must read key.path=value");
  const std::string path = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  // nest the value under the dotted path and load it like a file
  YAML::Node value_node;
  try {
    value_node = value.empty() ? YAML::Node(std::string()) : YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw InputError({"--set", 0, 0}, path, value, "value is not valid YAML: " + e.msg);
  }
  YAML::Node root = value_node;
  std::string rest = path;
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw InputError({"--set", 0, 0}, path, value, "empty component in key path");
    parts.push_back(part);
  }
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    YAML::Node parent(YAML::NodeType::Map);
    parent[*it] = root;
    root = parent;
  }
  try {
    YamlLoader loader(root, "--set", "", provenance);
    config.visit(loader);
    loader.refuse_unknown_keys();
  } catch (const InputError& e) {
    // the nested node carries no marks; restate the error in the user's terms
    throw InputError({"--set", 0, 0}, e.key().empty() ? path : e.key(), e.value().empty() ? value : e.value(), e.rule());
  }
}

void validate_config(const TrialConfig& config, const ConfigProvenance& provenance) {
  Validator check;
  config.validate(check);
  if (check.ok()) return;
  const ConfigIssue& first = check.issues().front();
  SourceLocation where{"configuration", 0, 0};
  if (auto it = provenance.find(first.field); it != provenance.end()) where = it->second;
  std::string rule = first.rule;
  if (check.issues().size() > 1) rule += " (and " + std::to_string(check.issues().size() - 1) + " more)";
  throw InputError(where, first.field, first.value, rule);
}

nlohmann::ordered_json config_to_json(const TrialConfig& config) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  JsonWriter writer(out);
  const_cast<TrialConfig&>(config).visit(writer);  // the writer only reads
  return out;
}

TrialConfig config_from_json(const nlohmann::json& json) {
  TrialConfig config;
  // JSON is YAML: one loader serves both
  apply_config_yaml(config, json.dump(), "<stored configuration>");
  return config;
}

std::vector<ConfigFieldInfo> describe_config(const TrialConfig& config) {
  std::vector<ConfigFieldInfo> out;
  Describer d(out, "");
  const_cast<TrialConfig&>(config).visit(d);
  return out;
}

}  // namespace explora
