// Seeds derived from seeds: the splitmix64 finaliser (Steele, Lea and Flood 2014), so that runs
// seeded (seed, r) get independent-looking streams.
#pragma once

#include <cstdint>

namespace mvnplan {

[[nodiscard]] inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

}  // namespace mvnplan
