// `.map` -> scenario YAML (map_import.h). The format's facts are in reference section 8: one
// `KEY = value` per line, `#` comments, counts that the tool honours over the lines present.
#include "explora/map_import.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "explora/error.h"

namespace explora {
namespace {

// the largest count a NUMWALLS-style line may give: far beyond any building, well inside an int
constexpr int kMaxCount = 1000000;

struct Entry {
  std::string key;
  std::vector<double> numbers;
  std::string raw;  // the value text
  int line = 0;
  int column = 0;  // of the value
};

// "WALL12" -> ("WALL", 12); keys without a trailing number give n = 0, numbers of more than 9
// digits n = -1 (they would overflow an int)
std::pair<std::string, int> split_index(const std::string& key) {
  std::size_t i = key.size();
  while (i > 0 && std::isdigit(static_cast<unsigned char>(key[i - 1]))) --i;
  if (i == key.size() || i == 0) return {key, 0};
  if (key.size() - i > 9) return {key.substr(0, i), -1};
  return {key.substr(0, i), std::stoi(key.substr(i))};
}

// settings copied into `defaults:`: .map key -> (section, field)
struct Setting {
  const char* section;
  const char* field;
};
const std::map<std::string, Setting>& settings() {
  static const std::map<std::string, Setting> table = {
      {"VABSMAX", {"robot", "v_max"}},          {"WABSMAX", {"robot", "w_max"}},
      {"alfa1", {"odometry", "alpha1"}},        {"alfa2", {"odometry", "alpha2"}},
      {"alfa3", {"odometry", "alpha3"}},        {"alfa4", {"odometry", "alpha4"}},
      {"f", {"camera", "focal_px"}},            {"I", {"camera", "baseline"}},
      {"distMAX", {"camera", "range_max"}},     {"distMIN", {"camera", "range_min"}},
      {"WIDTH", {"camera", "width_px"}},        {"HEIGHT", {"camera", "height_px"}},
      {"sigmar", {"camera", "sigma_r"}},        {"sigmac", {"camera", "sigma_c"}},
      {"sigmad", {"camera", "sigma_d"}},        {"camx", {"camera", "offset_x"}},
      {"camy", {"camera", "offset_y"}},         {"camz", {"camera", "offset_z"}},
      {"NUMPOINTS", {"laser", "beams"}},        {"LASERMINANGLE", {"laser", "angle_min_deg"}},
      {"LASERMAXANGLE", {"laser", "angle_max_deg"}}, {"LASERMAXDIST", {"laser", "range_max"}},
      {"LASERMINDIST", {"laser", "range_min"}}, {"LASERSIGMA", {"laser", "sigma"}},
      {"LASERX", {"laser", "offset_x"}},        {"LASERY", {"laser", "offset_y"}},
  };
  return table;
}

std::string num(double v) { return fmt::format("{}", v); }

}  // namespace

MapImport import_map_text(const std::string& text, const std::string& path) {
  MapImport out;
  std::map<std::string, Entry> single;              // counts and settings
  std::map<std::string, std::map<int, Entry>> lists;  // WALLn, FEATn, Rn
  std::istringstream in(text);
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (const std::size_t hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::size_t eq = line.find('=');
    const std::size_t key_start = line.find_first_not_of(" \t");
    if (eq == std::string::npos) {
      throw InputError({path, line_no, static_cast<int>(key_start) + 1}, "", line.substr(key_start), "expected KEY = value");
    }
    std::string key = line.substr(key_start, eq - key_start);
    key.erase(key.find_last_not_of(" \t") + 1);
    Entry e;
    e.key = key;
    e.line = line_no;
    const std::size_t value_start = line.find_first_not_of(" \t", eq + 1);
    e.column = static_cast<int>(value_start == std::string::npos ? eq + 2 : value_start + 1);
    e.raw = value_start == std::string::npos ? "" : line.substr(value_start);
    e.raw.erase(e.raw.find_last_not_of(" \t") + 1);
    if (key.empty()) throw InputError({path, line_no, static_cast<int>(key_start) + 1}, "", e.raw, "a key is missing before '='");
    const auto [stem, index] = split_index(key);
    if (index < 0)
      throw InputError({path, line_no, static_cast<int>(key_start) + 1}, key, e.raw, "the number in the key is too large");
    const bool listed = index > 0 && (stem == "WALL" || stem == "FEAT" || stem == "R");
    if (key != "GRIDMAP") {
      std::istringstream values(e.raw);
      for (std::string token; values >> token;) {
        char* end = nullptr;
        const double v = std::strtod(token.c_str(), &end);
        if (end == token.c_str() || *end != '\0' || !std::isfinite(v)) {
          throw InputError({path, line_no, e.column}, key, e.raw, "values must be numbers");
        }
        e.numbers.push_back(v);
      }
    }
    if (listed) {
      if (!lists[stem].emplace(index, e).second) throw InputError({path, line_no, 1}, key, e.raw, "duplicate key");
    } else if (!single.emplace(key, e).second) {
      throw InputError({path, line_no, 1}, key, e.raw, "duplicate key");
    }
  }

  auto count = [&](const char* key, std::size_t present) -> int {
    const auto it = single.find(key);
    if (it == single.end()) return static_cast<int>(present);
    const Entry& e = it->second;
    if (e.numbers.size() != 1 || e.numbers[0] < 0 || e.numbers[0] != std::floor(e.numbers[0])) {
      throw InputError({path, e.line, e.column}, key, e.raw, "must be a non-negative integer");
    }
    // checked before the conversion, which would be undefined beyond an int (found by the fuzzer)
    if (e.numbers[0] > kMaxCount)
      throw InputError({path, e.line, e.column}, key, e.raw, fmt::format("must be at most {}", kMaxCount));
    return static_cast<int>(e.numbers[0]);
  };
  const int descriptor = count("DESCRIPTORLENGTH", 0);
  // entries 1..n must all be there; entries beyond a count are dropped, as the tool does
  auto take = [&](const char* stem, const char* count_key, std::size_t arity, const char* shape) {
    std::vector<Entry> taken;
    const auto& entries = lists[stem];
    const int n = count(count_key, entries.size());
    for (int i = 1; i <= n; ++i) {
      const auto it = entries.find(i);
      if (it == entries.end()) {
        if (const auto counted = single.find(count_key); counted != single.end()) {
          const Entry& c = counted->second;
          throw InputError({path, c.line, c.column}, count_key, c.raw, fmt::format("{}{} is missing", stem, i));
        }
        // no count line: the entries themselves must run 1..n (found by the fuzzer)
        const Entry& first = entries.begin()->second;
        throw InputError({path, first.line, first.column}, first.key, first.raw,
                         fmt::format("{}{} is missing (without {}, the {} lines are numbered from 1)", stem, i,
                                     count_key, stem));
      }
      const Entry& e = it->second;
      if (e.numbers.size() < arity) throw InputError({path, e.line, e.column}, e.key, e.raw, fmt::format("must be {}", shape));
      taken.push_back(e);
    }
    int extra = 0;
    for (const auto& [i, e] : entries) extra += i > n;
    if (extra > 0) {
      out.warnings.push_back(fmt::format("{}:{}: {} {} line(s) beyond {} = {} ignored", path,
                                         entries.rbegin()->second.line, extra, stem, count_key, n));
    }
    return taken;
  };
  const std::vector<Entry> walls = take("WALL", "NUMWALLS", 4, "x1 y1 x2 y2");
  const std::vector<Entry> feats = take("FEAT", "NUMFEATURES", 3, "x y z then the descriptor");
  const std::vector<Entry> robots = take("R", "NUMROBOTS", 3, "x y theta");
  for (const Entry& f : feats) {
    if (static_cast<int>(f.numbers.size()) != 3 + descriptor) {
      throw InputError({path, f.line, f.column}, f.key, f.raw,
                       fmt::format("must hold x y z and DESCRIPTORLENGTH = {} descriptor value(s)", descriptor));
    }
  }
  if (walls.empty()) throw InputError({path, 0, 0}, "NUMWALLS", "0", "a scenario needs at least one WALLn line");

  // bounds: the box around everything the file places
  double xmin = walls[0].numbers[0], ymin = walls[0].numbers[1], xmax = xmin, ymax = ymin;
  auto grow = [&](double x, double y) {
    xmin = std::min(xmin, x);
    ymin = std::min(ymin, y);
    xmax = std::max(xmax, x);
    ymax = std::max(ymax, y);
  };
  for (const Entry& w : walls) {
    grow(w.numbers[0], w.numbers[1]);
    grow(w.numbers[2], w.numbers[3]);
  }
  for (const Entry& f : feats) grow(f.numbers[0], f.numbers[1]);
  for (const Entry& r : robots) grow(r.numbers[0], r.numbers[1]);

  std::string y = fmt::format("# imported from {} by `explora scenario import` (docs/maps.md)\n", path);
  y += fmt::format("name: {}\n", std::filesystem::path(path).stem().string());
  y += fmt::format("bounds: [{}, {}, {}, {}]\nwalls:\n", num(xmin), num(ymin), num(xmax), num(ymax));
  for (const Entry& w : walls) {
    y += fmt::format("  - [{}, {}, {}, {}]  # {}\n", num(w.numbers[0]), num(w.numbers[1]), num(w.numbers[2]),
                     num(w.numbers[3]), w.key);
  }
  if (!feats.empty()) {
    // the descriptor is the tool's landmark identity; the listed order gives explora's ids, and
    // appearance.descriptors=index makes each landmark's descriptor its id, as the tool does
    if (descriptor > 0)
      out.warnings.push_back(fmt::format(
          "{}: the {} FEAT descriptor(s) are replaced by each landmark's index (appearance.descriptors=index), as the "
          "original tool does on loading; the values stay in comments", path, feats.size()));
    y += "landmarks:\n  points:\n";
    for (const Entry& f : feats) {
      std::string d;
      for (int k = 0; k < descriptor; ++k) {
        if (k) d += ' ';
        d += num(f.numbers[3 + k]);
      }
      y += fmt::format("    - [{}, {}, {}]  # {}{}\n", num(f.numbers[0]), num(f.numbers[1]), num(f.numbers[2]), f.key,
                       descriptor > 0 ? " descriptor " + d : "");
    }
  }
  if (robots.empty()) {
    y += "robots:\n  placement: grouped-random\n";
  } else {
    y += "robots:\n  starts:\n";
    for (const Entry& r : robots) {
      y += fmt::format("    - [{}, {}, {}]  # {}\n", num(r.numbers[0]), num(r.numbers[1]), num(r.numbers[2]), r.key);
    }
  }
  std::map<std::string, std::vector<std::string>> defaults;  // section -> "field: value" lines
  static const char* const kIgnored[] = {"NUMWALLS", "NUMFEATURES", "DESCRIPTORLENGTH", "NUMROBOTS",
                                         "MAXNUMROBOTS", "GRIDMAP", "GRIDMAPTYPE", "LASERZ"};
  for (const auto& [key, e] : single) {
    if (key == "FOOTPRINT") {
      if (e.numbers.size() < 6 || e.numbers.size() % 2 != 0) {
        throw InputError({path, e.line, e.column}, key, e.raw, "must be x y pairs of at least 3 points");
      }
      std::string list;
      for (double v : e.numbers) list += (list.empty() ? "" : ", ") + num(v);
      defaults["robot"].push_back(fmt::format("footprint: [{}]", list));
      continue;
    }
    if (const auto it = settings().find(key); it != settings().end()) {
      if (e.numbers.size() != 1) throw InputError({path, e.line, e.column}, key, e.raw, "must be one number");
      defaults[it->second.section].push_back(fmt::format("{}: {}", it->second.field, num(e.numbers[0])));
      continue;
    }
    if (std::find(std::begin(kIgnored), std::end(kIgnored), key) == std::end(kIgnored)) {
      out.warnings.push_back(fmt::format("{}:{}: key '{}' has no explora counterpart and is ignored", path, e.line, key));
    } else if (key == "GRIDMAP" || key == "GRIDMAPTYPE" || key == "LASERZ") {
      out.warnings.push_back(fmt::format("{}:{}: key '{}' is ignored (the walls are rasterised instead)", path, e.line, key));
    }
  }
  if (!defaults.empty()) {
    y += "defaults:\n";
    for (const auto& [section, fields] : defaults) {
      y += fmt::format("  {}:\n", section);
      for (const std::string& f : fields) y += "    " + f + "\n";
    }
  }
  out.yaml = y;
  return out;
}

MapImport import_map_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "cannot read file");
  std::ostringstream text;
  text << in.rdbuf();
  return import_map_text(text.str(), path);
}

}  // namespace explora
