#include "mvnplan/core/input_error.hpp"

#include <cstddef>
#include <string>

namespace mvnplan {
namespace {

// Length of the valid UTF-8 sequence starting at text[i], or 0 when the bytes there are not
// one (overlong forms and surrogates count as invalid).
std::size_t utf8_sequence(const std::string& text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b = byte(i);
  std::size_t n = 0;
  unsigned min = 0;
  unsigned code = 0;
  if (b >= 0xc2 && b <= 0xdf) {
    n = 2, code = b & 0x1fU, min = 0x80;
  } else if (b >= 0xe0 && b <= 0xef) {
    n = 3, code = b & 0x0fU, min = 0x800;
  } else if (b >= 0xf0 && b <= 0xf4) {
    n = 4, code = b & 0x07U, min = 0x10000;
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xc0U) != 0x80U) return 0;
    code = (code << 6U) | (byte(i + k) & 0x3fU);
  }
  if (code < min || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff)) return 0;
  return n;
}

// One printable line: line breaks become spaces; other control characters and bytes that
// are not valid UTF-8 (binary junk quoted from a file) become \xNN escapes.
std::string one_line(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n' || c == '\r') {
      out += ' ';
      ++i;
    } else if (c < 0x20 || c == 0x7f) {
      static const char* kHex = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4U];
      out += kHex[c & 15U];
      ++i;
    } else if (c < 0x80) {
      out += static_cast<char>(c);
      ++i;
    } else if (const std::size_t n = utf8_sequence(text, i); n > 0) {
      out.append(text, i, n);
      i += n;
    } else {
      static const char* kHex = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4U];
      out += kHex[c & 15U];
      ++i;
    }
  }
  return out;
}

std::string compose(const std::string& source, const std::string& place, const std::string& problem) {
  std::string out = source.empty() ? std::string("input") : source;
  if (!place.empty()) out += ": " + place;
  out += ": " + problem;
  return out;
}

}  // namespace

InputError::InputError(std::string source, std::string place, std::string problem)
    : std::runtime_error(compose(one_line(source), one_line(place), one_line(problem))),
      source_(one_line(source)),
      place_(one_line(place)),
      problem_(one_line(problem)) {}

}  // namespace mvnplan
