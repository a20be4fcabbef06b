// ROS map loader: a map.yaml and its image. The input is the yaml text, then optionally the line
// "--image--" and the image bytes (PGM or PNG; written as map.pgm and map.png so either name in
// the yaml finds them). load_ros_map returns a map whose cells match its geometry, or throws
// InputError.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "explora/error.h"
#include "explora/ros_map.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace explora;
  const auto [yaml, image] = fuzz::split_at(fuzz::as_text(data, size), "\n--image--\n");
  fuzz::write_scratch("map.pgm", image);
  fuzz::write_scratch("map.png", image);
  const auto yaml_path = fuzz::write_scratch("map.yaml", yaml);
  try {
    const OccupancyMap map = load_ros_map(yaml_path.string());
    if (map.cells.size() != static_cast<std::size_t>(map.geometry.size())) std::abort();
  } catch (const InputError&) {
  }
  try {
    (void)read_gray_image(fuzz::write_scratch("image.pgm", image).string(), false);
  } catch (const InputError&) {
  }
  return 0;
}
