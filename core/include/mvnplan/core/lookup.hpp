// Small tables of (value, word) pairs, looked up both ways: the one place where an enum's
// words are written.
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>
#include <utility>

namespace mvnplan {

/// The word of `value` in `table`, or `fallback`.
template <class T, std::size_t N>
[[nodiscard]] const char* word_of(const std::pair<T, const char*> (&table)[N], T value, const char* fallback = "?") {
  for (const auto& [v, w] : table) {
    if (v == value) return w;
  }
  return fallback;
}

/// The value whose word is `word`, or nothing.
template <class T, std::size_t N>
[[nodiscard]] std::optional<T> value_of(const std::pair<T, const char*> (&table)[N], std::string_view word) {
  for (const auto& [v, w] : table) {
    if (word == w) return v;
  }
  return std::nullopt;
}

}  // namespace mvnplan
