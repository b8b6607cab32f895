// libFuzzer target: path files ("mvnplan-path/1" JSON, app/path_io.cpp), read and written
// back.
#include "fuzz_common.hpp"
#include "mvnplan/geometry/error.hpp"
#include "path_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const auto path = mvnplan::fuzz::write_scratch("path.json", data, size);
  try {
    const auto doc = mvnplan::app::read_path(path.string());
    (void)mvnplan::app::path_json(doc).size();
  } catch (const mvnplan::geometry::InputError&) {
  }
  return 0;
}
