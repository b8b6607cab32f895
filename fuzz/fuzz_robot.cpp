// libFuzzer target: robots ("mvnplan-robot/1" JSON, geometry/src/robot.cpp and the exact
// footprint checks of exact_robot.cpp).
#include "fuzz_common.hpp"
#include "mvnplan/geometry/error.hpp"
#include "mvnplan/geometry/robot.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const auto path = mvnplan::fuzz::write_scratch("robot.json", data, size);
  try {
    const auto robot = mvnplan::geometry::Robot::load(path);
    (void)robot.min_width();
  } catch (const mvnplan::geometry::InputError&) {
  }
  return 0;
}
