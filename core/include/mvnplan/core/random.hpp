// Seeds derived from seeds: the splitmix64 finaliser (Steele, Lea and Flood 2014), so that runs
// seeded (seed, r) get independent-looking streams; and the splitmix64 generator itself, for the
// Monte Carlo's many short runs (a state of one word, seeded for free).
#pragma once

#include <cstdint>
#include <limits>

namespace mvnplan {

[[nodiscard]] inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// The splitmix64 generator (Steele, Lea and Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014; Java's SplittableRandom): the finaliser of a Weyl sequence. It passes
/// BigCrush, and unlike std::mt19937_64 (312 words to seed, then 312 more made at the first draw)
/// it costs nothing to seed, which the Monte Carlo does once per run. A UniformRandomBitGenerator.
class SplitMix64 {
 public:
  using result_type = std::uint64_t;
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }
  result_type operator()() {
    const std::uint64_t out = splitmix64(state_);
    state_ += 0x9E3779B97F4A7C15ULL;
    return out;
  }

 private:
  std::uint64_t state_;
};

}  // namespace mvnplan
