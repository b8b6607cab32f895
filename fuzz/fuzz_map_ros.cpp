// libFuzzer target: ROS map_server maps (geometry/src/map_ros.cpp). The input is the YAML
// text, then a NUL byte, then the image bytes; the image is written as both image.pgm and
// image.png beside the YAML, so "image: image.pgm" or "image: image.png" reaches it (the
// reader chooses PGM or PNG by magic bytes, not by name).
#include <cstring>

#include "fuzz_common.hpp"
#include "mvnplan/geometry/error.hpp"
#include "mvnplan/geometry/map.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const auto* nul = static_cast<const uint8_t*>(std::memchr(data, 0, size));
  const std::size_t yaml_size = nul != nullptr ? static_cast<std::size_t>(nul - data) : size;
  const uint8_t* image = nul != nullptr ? nul + 1 : data + size;
  const std::size_t image_size = size - yaml_size - (nul != nullptr ? 1 : 0);
  const auto yaml = mvnplan::fuzz::write_scratch("map.yaml", data, yaml_size);
  mvnplan::fuzz::write_scratch("image.pgm", image, image_size);
  mvnplan::fuzz::write_scratch("image.png", image, image_size);
  mvnplan::fuzz::load_ros_map(yaml);
  return 0;
}
