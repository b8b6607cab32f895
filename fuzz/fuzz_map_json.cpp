// libFuzzer target: polygon maps ("mvnplan-map/1" JSON, geometry/src/map_json.cpp and the
// exact polygon checks of exact_map.cpp).
#include "fuzz_common.hpp"
#include "mvnplan/geometry/error.hpp"
#include "mvnplan/geometry/map.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const auto path = mvnplan::fuzz::write_scratch("map.json", data, size);
  try {
    const auto map = mvnplan::geometry::Map::load(path);
    (void)map.obstacles().size();
  } catch (const mvnplan::geometry::InputError&) {
  }
  return 0;
}
