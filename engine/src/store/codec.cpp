// How values go into and come out of the store's columns: times, grid blobs, poses, covariances.
#include <zlib.h>

#include <cctype>
#include <chrono>
#include <ctime>
#include <fmt/format.h>

#include "store_internal.h"

namespace explora::store_internal {

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count();
  const std::time_t seconds = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  return fmt::format("{:04d}-{:02d}-{:02d}T{:02d}:{:02d}:{:02d}.{:03d}Z", tm.tm_year + 1900, tm.tm_mon + 1,
                     tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms % 1000));
}

std::string compress_states(const std::vector<std::uint8_t>& states) {
  uLongf size = compressBound(static_cast<uLong>(states.size()));
  std::string out(size, '\0');
  // best speed: cell states are long runs, which level 1 already squeezes well
  const int rc = compress2(reinterpret_cast<Bytef*>(out.data()), &size, states.data(),
                           static_cast<uLong>(states.size()), Z_BEST_SPEED);
  if (rc != Z_OK) throw std::runtime_error(fmt::format("zlib: compress failed ({})", rc));
  out.resize(size);
  return out;
}

std::vector<std::uint8_t> decompress_states(std::string_view data, std::size_t cells) {
  std::vector<std::uint8_t> out(cells);
  uLongf size = static_cast<uLongf>(cells);
  const int rc = uncompress(out.data(), &size, reinterpret_cast<const Bytef*>(data.data()),
                            static_cast<uLong>(data.size()));
  if (rc != Z_OK || size != cells)
    throw std::runtime_error(fmt::format("zlib: grid blob is corrupt ({}, {} of {} cells)", rc, size, cells));
  return out;
}

std::string file_uri(const std::string& path, const char* query) {
  std::string uri = "file:";
  for (const unsigned char c : path) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~')
      uri += static_cast<char>(c);
    else
      uri += fmt::format("%{:02X}", c);
  }
  return uri + query;
}

void put_pose(sqlite::Statement& s, int first, const Pose2& p) {
  s.bind(first, p.x);
  s.bind(first + 1, p.y);
  s.bind(first + 2, p.theta);
}

Pose2 get_pose(const sqlite::Statement& s, int first) {
  return {s.column_double(first), s.column_double(first + 1), s.column_double(first + 2)};
}

void put_upper(sqlite::Statement& s, int first, const Eigen::Matrix3d& m) {
  s.bind(first, m(0, 0));
  s.bind(first + 1, m(0, 1));
  s.bind(first + 2, m(0, 2));
  s.bind(first + 3, m(1, 1));
  s.bind(first + 4, m(1, 2));
  s.bind(first + 5, m(2, 2));
}

Eigen::Matrix3d get_upper(const sqlite::Statement& s, int first) {
  const double a = s.column_double(first), b = s.column_double(first + 1), c = s.column_double(first + 2);
  const double d = s.column_double(first + 3), e = s.column_double(first + 4), f = s.column_double(first + 5);
  Eigen::Matrix3d m;
  m << a, b, c, b, d, e, c, e, f;
  return m;
}

}  // namespace explora::store_internal
