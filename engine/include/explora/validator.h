// Config structs (one per module) follow one protocol, so that YAML loading, `--set` overrides,
// the JSON stored with every trial and `explora list` all come from one field list:
//
//   struct LaserConfig {
//     int beams = 300;  // count; typically 300
//     template <class V> void visit(V& v) { v.field("beams", beams, "count", "beams per scan"); }
//     void validate(Validator& check) const { check.gt("beams", beams, 0); }
//   };
//
// Nested structs are visited with v.section("name", member). Field types: bool, int,
// std::uint64_t, double, std::string, std::vector<double>.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace explora {

/// One broken rule in a configuration: the dotted field path, its value and the rule.
struct ConfigIssue {
  std::string field;
  std::string value;
  std::string rule;
};

/// Collects broken rules with the dotted path of each field.
class Validator {
 public:
  explicit Validator(std::string prefix = "") : prefix_(std::move(prefix)) {}

  /// A validator for a nested section whose issues land in this one.
  Validator nested(const std::string& section) {
    Validator v(path(section));
    v.sink_ = sink();
    return v;
  }

  void require(bool ok, const std::string& field, const std::string& value, const std::string& rule) {
    if (!ok) sink()->push_back({path(field), value, rule});
  }
  template <class T> void gt(const std::string& field, T value, T bound) {
    require(value > bound, field, str(value), "must be > " + str(bound));
  }
  template <class T> void ge(const std::string& field, T value, T bound) {
    require(value >= bound, field, str(value), "must be >= " + str(bound));
  }
  template <class T> void le(const std::string& field, T value, T bound) {
    require(value <= bound, field, str(value), "must be <= " + str(bound));
  }
  template <class T> void in_range(const std::string& field, T value, T lo, T hi) {
    require(value >= lo && value <= hi, field, str(value),
            "must be in [" + str(lo) + ", " + str(hi) + "]");
  }
  void one_of(const std::string& field, const std::string& value, const std::vector<std::string>& allowed) {
    bool ok = false;
    std::string list;
    for (const auto& a : allowed) {
      ok = ok || a == value;
      list += (list.empty() ? "" : ", ") + a;
    }
    require(ok, field, value, "must be one of: " + list);
  }

  const std::vector<ConfigIssue>& issues() const { return *sink(); }
  bool ok() const { return sink()->empty(); }

  template <class T> static std::string str(const T& v) {
    std::ostringstream os;
    os << v;
    return os.str();
  }

 private:
  std::string path(const std::string& field) const { return prefix_.empty() ? field : prefix_ + "." + field; }
  std::vector<ConfigIssue>* sink() const { return sink_ ? sink_ : &own_; }

  std::string prefix_;
  mutable std::vector<ConfigIssue> own_;
  std::vector<ConfigIssue>* sink_ = nullptr;
};

}  // namespace explora
