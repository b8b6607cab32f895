// libFuzzer target: MovingAI scenarios (*.scen, geometry/src/map_movingai.cpp), read both
// against an in-memory 8 x 8 grid map and without a map (height 8).
#include <vector>

#include "fuzz_common.hpp"
#include "mvnplan/geometry/error.hpp"
#include "mvnplan/geometry/map.hpp"
#include "mvnplan/geometry/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using mvnplan::geometry::Map;
  using mvnplan::geometry::Raster;
  static const Map grid = [] {
    Raster r;
    r.width = 8;
    r.height = 8;
    r.resolution = 1.0;
    r.blocked.assign(64, 0);
    r.blocked[9] = 1;
    return Map::from_raster("grid8", r);
  }();
  const auto path = mvnplan::fuzz::write_scratch("queries.scen", data, size);
  try {
    (void)mvnplan::geometry::read_scen(path, grid).size();
  } catch (const mvnplan::geometry::InputError&) {
  }
  try {
    (void)mvnplan::geometry::read_scen(path, 8, 0.25).size();
  } catch (const mvnplan::geometry::InputError&) {
  }
  return 0;
}
