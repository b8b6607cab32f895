// libFuzzer target: MovingAI grids (*.map, geometry/src/map_movingai.cpp).
#include "fuzz_common.hpp"
#include "mvnplan/geometry/error.hpp"
#include "mvnplan/geometry/map.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const auto path = mvnplan::fuzz::write_scratch("grid.map", data, size);
  try {
    const auto map = mvnplan::geometry::Map::load(path, {.cell_size = 0.5});
    (void)map.raster()->blocked_count();
  } catch (const mvnplan::geometry::InputError&) {
  }
  return 0;
}
