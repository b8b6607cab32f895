// A number as the shortest text that reads back as the same double ("0.05", "-1", "1e+12",
// "nan", "inf"): for messages, parameters and files.
#pragma once

#include <array>
#include <charconv>
#include <cmath>
#include <string>

namespace mvnplan {

[[nodiscard]] inline std::string shortest_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

}  // namespace mvnplan
