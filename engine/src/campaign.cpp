// Campaign files (docs/campaigns.md): parsing with located errors, and the deterministic
// expansion into trial specs.
#include "explora/campaign.h"

#include <yaml-cpp/yaml.h>

#include <cassert>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "explora/trial.h"
#include "yaml_location.h"

namespace explora {
namespace {

namespace fs = std::filesystem;

constexpr const char* kKnownKeys[] = {"name", "scenarios", "planners", "slam", "robots", "seeds", "config", "sweep"};
// a seeds: {count: K} beyond this is surely a typo (and would expand into millions of trials)
constexpr long long kMaxSeedCount = 100000;

std::string read_text(const std::string& path, const SourceLocation& where, const std::string& key) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where, key, path, "cannot read this file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class CampaignParser {
 public:
  CampaignParser(std::string source, std::string base_dir) : source_(std::move(source)), base_dir_(std::move(base_dir)) {}

  Campaign parse(const std::string& text) {
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      throw InputError({source_, e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg);
    }
    if (!root.IsMap()) throw InputError(location_of(root, source_), "", yaml_text(root), "a campaign file is a mapping of keys");
    for (auto it = root.begin(); it != root.end(); ++it) {
      const std::string key = it->first.Scalar();
      bool known = false;
      for (const char* k : kKnownKeys) known = known || key == k;
      if (!known) {
        std::string keys;
        for (const char* k : kKnownKeys) keys += (keys.empty() ? "" : ", ") + std::string(k);
        bad(it->first, key, yaml_text(it->second), "unknown key; known keys: " + keys);
      }
    }
    Campaign c;
    c.source_path = source_;
    const YAML::Node name = root["name"];
    if (!name.IsDefined() || name.IsNull()) bad(root, "name", "", "is required");
    if (!name.IsScalar() || name.Scalar().empty()) bad(name, "name", yaml_text(name), "must be a non-empty string");
    c.name = name.Scalar();

    const YAML::Node scenarios = root["scenarios"];
    if (!scenarios.IsDefined() || scenarios.IsNull()) bad(root, "scenarios", "", "is required");
    for (const auto& s : strings(scenarios, "scenarios")) c.scenarios.push_back({resolve_scenario(s), s.where});
    c.planners = strings(root["planners"], "planners");
    c.slam = strings(root["slam"], "slam");
    c.robots = robots(root["robots"]);
    c.seeds = seeds(root["seeds"]);
    if (const YAML::Node config = root["config"]; config.IsDefined() && !config.IsNull()) {
      if (!config.IsScalar() || config.Scalar().empty()) bad(config, "config", yaml_text(config), "must be a file path");
      const fs::path p = resolve(config.Scalar());
      std::error_code ec;  // a name too long for the file system is just not a file
      if (!fs::is_regular_file(p, ec)) bad(config, "config", config.Scalar(), "no such file (relative to the campaign file: " + p.string() + ")");
      c.config = Located<std::string>{p.string(), location_of(config, source_)};
    }
    c.sweep = sweep(root["sweep"]);
    return c;
  }

 private:
  [[noreturn]] void bad(const YAML::Node& node, const std::string& key, const std::string& value,
                        const std::string& rule) const {
    throw InputError(location_of(node, source_), key, value, rule);
  }

  fs::path resolve(const std::string& path) const {
    const fs::path p(path);
    return p.is_absolute() || base_dir_.empty() ? p : fs::path(base_dir_) / p;
  }

  // a file (relative to the campaign file) wins over a bundled scenario of the same name
  std::string resolve_scenario(const Located<std::string>& s) const {
    const fs::path p = resolve(s.value);
    std::error_code ec;  // a name too long for the file system is just not a file (found by the fuzzer)
    if (fs::is_regular_file(p, ec)) return p.string();
    for (const auto& name : bundled_scenario_names())
      if (name == s.value) return name;
    std::string names;
    for (const auto& n : bundled_scenario_names()) names += (names.empty() ? "" : ", ") + n;
    throw InputError(s.where, "scenarios", s.value,
                     fmt::format("no such file ({}) and no bundled scenario of that name (bundled: {})", p.string(), names));
  }

  // an optional non-empty list of distinct strings
  std::vector<Located<std::string>> strings(const YAML::Node& node, const std::string& key) const {
    std::vector<Located<std::string>> out;
    if (!node.IsDefined() || node.IsNull()) return out;
    if (!node.IsSequence() || node.size() == 0) bad(node, key, yaml_text(node), "must be a non-empty list");
    std::set<std::string> seen;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const YAML::Node item = node[i];
      const std::string path = fmt::format("{}[{}]", key, i);
      if (!item.IsScalar() || item.Scalar().empty()) bad(item, path, yaml_text(item), "must be a non-empty string");
      if (!seen.insert(item.Scalar()).second) bad(item, path, item.Scalar(), "listed twice");
      out.push_back({item.Scalar(), location_of(item, source_)});
    }
    return out;
  }

  long long integer(const YAML::Node& node, const std::string& key, long long lo, long long hi, const char* rule) const {
    if (!node.IsScalar()) bad(node, key, yaml_text(node), rule);
    long long v = 0;
    try {
      v = node.as<long long>();
    } catch (const YAML::Exception&) {
      bad(node, key, yaml_text(node), rule);
    }
    if (v < lo || v > hi) bad(node, key, node.Scalar(), rule);
    return v;
  }

  std::vector<Located<int>> robots(const YAML::Node& node) const {
    std::vector<Located<int>> out;
    if (!node.IsDefined() || node.IsNull()) return out;
    if (!node.IsSequence() || node.size() == 0) bad(node, "robots", yaml_text(node), "must be a non-empty list of team sizes");
    std::set<long long> seen;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string path = fmt::format("robots[{}]", i);
      const long long v = integer(node[i], path, 1, 1 << 20, "must be an integer >= 1");
      if (!seen.insert(v).second) bad(node[i], path, node[i].Scalar(), "listed twice");
      out.push_back({static_cast<int>(v), location_of(node[i], source_)});
    }
    return out;
  }

  std::vector<Located<std::uint64_t>> seeds(const YAML::Node& node) const {
    std::vector<Located<std::uint64_t>> out;
    if (!node.IsDefined() || node.IsNull()) return out;
    if (node.IsMap()) {
      for (auto it = node.begin(); it != node.end(); ++it)
        if (it->first.Scalar() != "count")
          bad(it->first, "seeds." + it->first.Scalar(), yaml_text(it->second), "unknown key; known keys: count");
      const YAML::Node count = node["count"];
      if (!count.IsDefined()) bad(node, "seeds.count", yaml_text(node), "is required in the {count: K} form");
      const long long k = integer(count, "seeds.count", 1, kMaxSeedCount,
                                  "must be an integer in [1, 100000] (seeds 1..K)");
      for (long long s = 1; s <= k; ++s) out.push_back({static_cast<std::uint64_t>(s), location_of(count, source_)});
      return out;
    }
    if (!node.IsSequence() || node.size() == 0)
      bad(node, "seeds", yaml_text(node), "must be a non-empty list of seeds or {count: K}");
    std::set<std::uint64_t> seen;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const YAML::Node item = node[i];
      const std::string path = fmt::format("seeds[{}]", i);
      std::uint64_t v = 0;
      if (!item.IsScalar() || item.Scalar().empty() || item.Scalar()[0] == '-') bad(item, path, yaml_text(item), "must be a non-negative integer");
      try {
        v = item.as<std::uint64_t>();
      } catch (const YAML::Exception&) {
        bad(item, path, yaml_text(item), "must be a non-negative integer");
      }
      if (!seen.insert(v).second) bad(item, path, item.Scalar(), "listed twice");
      out.push_back({v, location_of(item, source_)});
    }
    return out;
  }

  std::vector<SweepAxis> sweep(const YAML::Node& node) const {
    std::vector<SweepAxis> out;
    if (!node.IsDefined() || node.IsNull()) return out;
    if (!node.IsMap()) bad(node, "sweep", yaml_text(node), "must be a mapping {key.path: [values], ...}");
    for (auto it = node.begin(); it != node.end(); ++it) {
      SweepAxis axis;
      axis.key = {it->first.Scalar(), location_of(it->first, source_)};
      const std::string path = "sweep." + axis.key.value;
      const YAML::Node values = it->second;
      if (!values.IsSequence() || values.size() == 0) bad(values, path, yaml_text(values), "must be a non-empty list of values");
      std::set<std::string> seen;
      for (std::size_t i = 0; i < values.size(); ++i) {
        const std::string text = yaml_text(values[i]);
        if (!seen.insert(text).second) bad(values[i], fmt::format("{}[{}]", path, i), text, "listed twice");
        axis.values.push_back({text, location_of(values[i], source_)});
      }
      out.push_back(std::move(axis));
    }
    return out;
  }

  std::string source_;
  std::string base_dir_;
};

// an error raised while applying a campaign value, restated at that value in the campaign file
[[noreturn]] void restate(const InputError& e, const SourceLocation& where, const std::string& campaign_key) {
  const std::string key = e.key().empty() ? campaign_key : e.key();
  throw InputError(where, key, e.value(), e.rule().empty() ? e.what() : e.rule());
}

}  // namespace

Campaign parse_campaign(const std::string& text, const std::string& path_for_errors, const std::string& base_dir) {
  return CampaignParser(path_for_errors, base_dir).parse(text);
}

Campaign load_campaign(const std::string& path) {
  const std::string text = read_text(path, {path, 0, 0}, "campaign");
  return parse_campaign(text, path, fs::path(path).parent_path().string());
}

namespace {

// an absent list counts as the base configuration's single value
double at_least_one(std::size_t n) { return static_cast<double>(std::max<std::size_t>(n, 1)); }

double sweep_combinations(const Campaign& c) {
  double combinations = 1;
  for (const SweepAxis& axis : c.sweep) combinations *= static_cast<double>(axis.values.size());
  return combinations;
}

}  // namespace

double planned_trial_count(const Campaign& c) {
  return static_cast<double>(c.scenarios.size()) * at_least_one(c.planners.size()) * at_least_one(c.slam.size()) *
         at_least_one(c.robots.size()) * at_least_one(c.seeds.size()) * sweep_combinations(c);
}

std::vector<TrialSpec> expand_campaign(const Campaign& c) {
  if (const double planned = planned_trial_count(c); planned > kMaxCampaignTrials)
    throw InputError({c.source_path, 0, 0}, "campaign", c.name,
                     fmt::format("expands into {:.0f} trials ({} scenarios x {:.0f} planners x {:.0f} slam x {:.0f} team "
                                 "sizes x {:.0f} seeds x {:.0f} sweep combinations), more than the {:.0f} one campaign "
                                 "may hold; split it into several",
                                 planned, c.scenarios.size(), at_least_one(c.planners.size()), at_least_one(c.slam.size()),
                                 at_least_one(c.robots.size()), at_least_one(c.seeds.size()), sweep_combinations(c),
                                 kMaxCampaignTrials));
  std::string config_text;
  if (c.config) config_text = read_text(c.config->value, c.config->where, "config");

  // the cartesian product of the sweep, first key outermost
  std::vector<std::vector<std::size_t>> combos{{}};
  for (const SweepAxis& axis : c.sweep) {
    std::vector<std::vector<std::size_t>> next;
    for (const auto& combo : combos)
      for (std::size_t v = 0; v < axis.values.size(); ++v) {
        next.push_back(combo);
        next.back().push_back(v);
      }
    combos = std::move(next);
  }

  // an absent list is the base configuration's single value
  const std::vector<std::optional<Located<std::string>>> planners = [&] {
    std::vector<std::optional<Located<std::string>>> v(c.planners.begin(), c.planners.end());
    if (v.empty()) v.emplace_back();
    return v;
  }();
  const std::vector<std::optional<Located<std::string>>> slams = [&] {
    std::vector<std::optional<Located<std::string>>> v(c.slam.begin(), c.slam.end());
    if (v.empty()) v.emplace_back();
    return v;
  }();
  std::vector<std::optional<Located<int>>> robots(c.robots.begin(), c.robots.end());
  if (robots.empty()) robots.emplace_back();
  std::vector<std::optional<Located<std::uint64_t>>> seeds(c.seeds.begin(), c.seeds.end());
  if (seeds.empty()) seeds.emplace_back();

  std::vector<TrialSpec> specs;
  std::map<std::string, std::size_t> by_id;
  for (const auto& scenario_entry : c.scenarios) {
    auto scenario = std::make_shared<const Scenario>(load_scenario(scenario_entry.value));
    TrialConfig base;
    ConfigProvenance base_provenance;
    apply_scenario_defaults(base, *scenario);
    if (c.config) apply_config_yaml(base, config_text, c.config->value, &base_provenance);
    for (const auto& planner : planners)
      for (const auto& slam : slams)
        for (const auto& team : robots)
          for (const auto& combo : combos)
            for (const auto& seed : seeds) {
              TrialSpec spec;
              spec.scenario = scenario;
              spec.config = base;
              ConfigProvenance provenance = base_provenance;
              if (planner) {
                spec.config.planner.name = planner->value;
                provenance["planner.name"] = planner->where;
              }
              if (slam) {
                spec.config.slam.backend = slam->value;
                provenance["slam.backend"] = slam->where;
              }
              if (team) {
                spec.config.robots = team->value;
                provenance["robots"] = team->where;
              }
              if (seed) {
                spec.config.seed = seed->value;
                provenance["seed"] = seed->where;
              }
              for (std::size_t a = 0; a < combo.size(); ++a) {
                const SweepAxis& axis = c.sweep[a];
                const Located<std::string>& value = axis.values[combo[a]];
                const std::string assignment = axis.key.value + "=" + value.value;
                try {
                  apply_config_override(spec.config, assignment);
                } catch (const InputError& e) {
                  restate(e, value.where, "sweep." + axis.key.value);
                }
                provenance[axis.key.value] = value.where;
                spec.overrides.push_back(assignment);
              }
              try {
                validate_config(spec.config, provenance);
              } catch (const InputError& e) {
                // a rule broken by a field nobody set in the campaign: say which trial it is
                if (e.where().file != "configuration") throw;
                throw InputError({c.source_path, 0, 0}, e.key(), e.value(),
                                 fmt::format("{} (scenario {}, planner {}, robots {})", e.rule(), scenario->name,
                                             spec.config.planner.name, spec.config.robots));
              }
              spec.index = static_cast<int>(specs.size());
              spec.trial_id = make_trial_id(*scenario, spec.config);
              if (auto [it, fresh] = by_id.emplace(spec.trial_id, specs.size()); !fresh)
                throw InputError({c.source_path, 0, 0}, "trial_id", spec.trial_id,
                                 fmt::format("trials {} and {} have the same inputs (a sweep value that repeats the "
                                             "base configuration?); every trial must differ",
                                             it->second, spec.index));
              specs.push_back(std::move(spec));
            }
  }
  return specs;
}

}  // namespace explora
