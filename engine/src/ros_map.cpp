// map_server maps: the yaml descriptor, a small PGM reader/writer of our own and libpng for PNG.
#include "explora/ros_map.h"

#include <fmt/format.h>
#include <png.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "explora/error.h"
#include "explora/rng.h"

namespace explora {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxImageSide = 20000;  // px; a guard against a corrupt header eating all memory

std::string read_bytes(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError({path, 0, 0}, "cannot read file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw InputError({path, 0, 0}, "cannot read file");
  return text.str();
}

// PGM header tokens, skipping '#' comments
class PgmHeader {
 public:
  PgmHeader(const std::string& bytes, const std::string& path) : bytes_(bytes), path_(path) {}
  int next_int() {
    skip_space();
    if (pos_ >= bytes_.size() || !std::isdigit(static_cast<unsigned char>(bytes_[pos_]))) {
      throw InputError({path_, 0, 0}, "not a valid PGM file: bad header");
    }
    long value = 0;
    while (pos_ < bytes_.size() && std::isdigit(static_cast<unsigned char>(bytes_[pos_]))) {
      value = value * 10 + (bytes_[pos_++] - '0');
      if (value > 1000000) throw InputError({path_, 0, 0}, "not a valid PGM file: header number too large");
    }
    return static_cast<int>(value);
  }
  void skip_space() {
    while (pos_ < bytes_.size()) {
      const char c = bytes_[pos_];
      if (c == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else {
        break;
      }
    }
  }
  std::size_t pos() const { return pos_; }
  void advance(std::size_t n) { pos_ += n; }

 private:
  const std::string& bytes_;
  const std::string& path_;
  std::size_t pos_ = 2;
};

GrayImage read_pgm(const std::string& bytes, const std::string& path) {
  const bool binary = bytes[1] == '5';
  PgmHeader header(bytes, path);
  GrayImage image;
  image.width = header.next_int();
  image.height = header.next_int();
  const int maxval = header.next_int();
  if (image.width <= 0 || image.height <= 0 || image.width > kMaxImageSide || image.height > kMaxImageSide) {
    throw InputError({path, 0, 0}, fmt::format("PGM size {}x{} is outside 1..{}", image.width, image.height, kMaxImageSide));
  }
  if (maxval <= 0 || maxval > 65535) throw InputError({path, 0, 0}, "PGM maxval must be 1..65535");
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  image.value.resize(n);
  auto scaled = [&](int v) { return static_cast<std::uint8_t>(maxval == 255 ? v : (v * 255 + maxval / 2) / maxval); };
  if (binary) {
    header.advance(1);  // exactly one whitespace byte ends the header
    const std::size_t bpp = maxval > 255 ? 2 : 1;
    if (bytes.size() < header.pos() + n * bpp) throw InputError({path, 0, 0}, "PGM file is truncated");
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + header.pos());
    for (std::size_t i = 0; i < n; ++i) {
      const int v = bpp == 2 ? (p[2 * i] << 8) | p[2 * i + 1] : p[i];
      if (v > maxval) throw InputError({path, 0, 0}, "PGM pixel exceeds maxval");
      image.value[i] = scaled(v);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const int v = header.next_int();
      if (v > maxval) throw InputError({path, 0, 0}, "PGM pixel exceeds maxval");
      image.value[i] = scaled(v);
    }
  }
  return image;
}

GrayImage read_png(const std::string& bytes, const std::string& path, bool average_alpha) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size())) {
    throw InputError({path, 0, 0}, fmt::format("not a readable PNG file: {}", png.message));
  }
  if (static_cast<int>(png.width) > kMaxImageSide || static_cast<int>(png.height) > kMaxImageSide) {
    png_image_free(&png);
    throw InputError({path, 0, 0}, fmt::format("PNG size {}x{} exceeds {}", png.width, png.height, kMaxImageSide));
  }
  // 8-bit samples in the file's own channel layout, so grey stays one channel
  png.format &= ~static_cast<png_uint_32>(PNG_FORMAT_FLAG_LINEAR | PNG_FORMAT_FLAG_COLORMAP);
  const int channels = PNG_IMAGE_SAMPLE_CHANNELS(png.format);
  const bool has_alpha = (png.format & PNG_FORMAT_FLAG_ALPHA) != 0;
  std::vector<std::uint8_t> buffer(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, buffer.data(), 0, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw InputError({path, 0, 0}, fmt::format("not a readable PNG file: {}", message));
  }
  GrayImage image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  image.value.resize(n);
  if (has_alpha) image.alpha.resize(n);
  const int colour = has_alpha ? channels - 1 : channels;
  const int averaged = has_alpha && average_alpha ? channels : colour;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* px = &buffer[i * channels];
    int sum = 0;
    for (int k = 0; k < averaged; ++k) sum += px[k];
    image.value[i] = static_cast<std::uint8_t>(sum / averaged);
    if (has_alpha) image.alpha[i] = px[channels - 1];
  }
  return image;
}

std::string ros_value_text(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "";
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out.SetSeqFormat(YAML::Flow);
  out << node;
  return out.c_str();
}

}  // namespace

GrayImage read_gray_image(const std::string& path, bool average_alpha) {
  const std::string bytes = read_bytes(path);
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '2' || bytes[1] == '5')) return read_pgm(bytes, path);
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), "\x89PNG\r\n\x1a\n", 8) == 0) return read_png(bytes, path, average_alpha);
  throw InputError({path, 0, 0}, "unsupported image format (expected PGM P2/P5 or PNG)");
}

OccupancyMap load_ros_map(const std::string& yaml_path) {
  const std::string text = read_bytes(yaml_path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError({yaml_path, e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg);
  }
  auto where = [&](const YAML::Node& n) {
    const YAML::Mark m = n.Mark();
    return m.line < 0 ? SourceLocation{yaml_path, 0, 0} : SourceLocation{yaml_path, m.line + 1, m.column + 1};
  };
  auto fail = [&](const YAML::Node& n, const std::string& key, const std::string& rule) -> void {
    throw InputError(where(n), key, ros_value_text(n), rule);
  };
  if (!root.IsMap()) throw InputError(where(root), "", ros_value_text(root), "a map.yaml must be a YAML mapping");
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.Scalar();
    static const char* const kAllowed[] = {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"};
    if (std::find(std::begin(kAllowed), std::end(kAllowed), key) == std::end(kAllowed)) {
      fail(it->second, key, "unknown key (allowed: image, resolution, origin, negate, occupied_thresh, free_thresh, mode)");
    }
  }
  auto number = [&](const char* key, bool required, double fallback) {
    const YAML::Node n = root[key];
    if (!n) {
      if (required) throw InputError(where(root), key, "", "is required");
      return fallback;
    }
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) fail(n, key, "must be a number");
    return v;
  };

  OccupancyMap map;
  map.yaml_path = yaml_path;
  const YAML::Node image = root["image"];
  if (!image) throw InputError(where(root), "image", "", "is required");
  if (!image.IsScalar() || image.Scalar().empty()) fail(image, "image", "must be a file name");
  fs::path image_path = image.Scalar();
  if (image_path.is_relative()) image_path = fs::path(yaml_path).parent_path() / image_path;
  map.image_path = image_path.lexically_normal().string();

  const double resolution = number("resolution", true, 0.0);
  if (!(resolution > 0.0)) fail(root["resolution"], "resolution", "must be > 0");
  double origin[3] = {0.0, 0.0, 0.0};
  if (const YAML::Node n = root["origin"]) {
    if (!n.IsSequence() || n.size() != 3) fail(n, "origin", "must be a list of 3 numbers [x, y, yaw]");
    for (int i = 0; i < 3; ++i) {
      if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], origin[i]) || !std::isfinite(origin[i])) {
        fail(n, "origin", "must be a list of 3 numbers [x, y, yaw]");
      }
    }
  } else {
    throw InputError(where(root), "origin", "", "is required");
  }
  const double occupied_thresh = number("occupied_thresh", false, 0.65);
  const double free_thresh = number("free_thresh", false, 0.196);
  if (occupied_thresh < 0.0 || occupied_thresh > 1.0) fail(root["occupied_thresh"], "occupied_thresh", "must be in [0, 1]");
  if (free_thresh < 0.0 || free_thresh > occupied_thresh) {
    fail(root["free_thresh"] ? root["free_thresh"] : root, "free_thresh", "must be in [0, occupied_thresh]");
  }
  bool negate = false;
  if (const YAML::Node n = root["negate"]) {
    int v = 0;
    bool b = false;
    if (YAML::convert<int>::decode(n, v) && (v == 0 || v == 1)) {
      negate = v == 1;
    } else if (YAML::convert<bool>::decode(n, b)) {
      negate = b;
    } else {
      fail(n, "negate", "must be 0 or 1");
    }
  }
  bool scale = false;
  if (const YAML::Node n = root["mode"]) {
    const std::string mode = n.IsScalar() ? n.Scalar() : "";
    if (mode == "scale") {
      scale = true;
    } else if (mode == "raw") {
      fail(n, "mode", "'raw' is not supported: its pixel values are not occupancies (use trinary or scale)");
    } else if (mode != "trinary") {
      fail(n, "mode", "must be trinary or scale");
    }
  }

  // map_server averages alpha in with the colours in trinary mode; scale mode reads it as "unknown"
  const GrayImage img = read_gray_image(map.image_path, !scale);
  const std::string image_bytes = read_bytes(map.image_path);
  map.digest = fmt::format("{:016x}", fnv1a64(image_bytes.data(), image_bytes.size(), fnv1a64(text.data(), text.size())));
  map.origin_yaw = origin[2];
  map.geometry.origin_x = origin[0];
  map.geometry.origin_y = origin[1];
  map.geometry.resolution = resolution;
  map.geometry.width = img.width;
  map.geometry.height = img.height;
  map.cells.assign(map.geometry.size(), kMapUnknown);
  for (int row = 0; row < img.height; ++row) {
    const int iy = img.height - 1 - row;  // image row 0 is the top of the map
    for (int ix = 0; ix < img.width; ++ix) {
      const std::size_t i = static_cast<std::size_t>(row) * img.width + ix;
      int x = img.value[i];
      if (negate) x = 255 - x;
      const double p = (255 - x) / 255.0;
      std::int8_t v = kMapUnknown;
      if (p > occupied_thresh) {
        v = kMapOccupied;
      } else if (p < free_thresh) {
        v = kMapFree;
      } else if (scale && (img.alpha.empty() || img.alpha[i] != 0)) {
        v = static_cast<std::int8_t>(1 + 98 * (p - free_thresh) / (occupied_thresh - free_thresh));
      }
      map.cells[map.geometry.index(ix, iy)] = v;
    }
  }
  return map;
}

void save_ros_map(const std::string& yaml_path, const GridGeometry& g, const std::vector<std::int8_t>& cells) {
  const fs::path yaml(yaml_path);
  const fs::path pgm = fs::path(yaml).replace_extension(".pgm");
  std::string data = fmt::format("P5\n# CREATOR: explora {:.3f} m/pix\n{} {}\n255\n", g.resolution, g.width, g.height);
  const std::size_t header = data.size();
  data.resize(header + static_cast<std::size_t>(g.size()));
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      const std::int8_t v = cells[g.index(ix, iy)];
      // map_saver's values; rows flipped because the image's first row is the map's top
      const unsigned char px = v == kMapFree ? 254 : v == kMapOccupied ? 0 : 205;
      data[header + static_cast<std::size_t>(g.height - 1 - iy) * g.width + ix] = static_cast<char>(px);
    }
  }
  std::ofstream out(pgm, std::ios::binary);
  out << data;
  if (!out) throw InputError({pgm.string(), 0, 0}, "cannot write file");
  std::ofstream y(yaml);
  y << fmt::format(
      "image: {}\nresolution: {}\norigin: [{}, {}, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
      pgm.filename().string(), g.resolution, g.origin_x, g.origin_y);
  if (!y) throw InputError({yaml.string(), 0, 0}, "cannot write file");
}

}  // namespace explora
