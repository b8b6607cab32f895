// libFuzzer target: the PGM (P5/P2) and PNG readers alone, behind a fixed valid YAML, so
// every input byte is image data (geometry/src/map_ros.cpp parse_pgm, parse_png).
#include "fuzz_common.hpp"
#include "mvnplan/geometry/error.hpp"
#include "mvnplan/geometry/map.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const std::string kYaml =
      "image: image.bin\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
      "free_thresh: 0.196\n";
  static const auto yaml = mvnplan::fuzz::write_scratch(
      "map.yaml", reinterpret_cast<const uint8_t*>(kYaml.data()), kYaml.size());
  mvnplan::fuzz::write_scratch("image.bin", data, size);
  mvnplan::fuzz::load_ros_map(yaml);
  return 0;
}
