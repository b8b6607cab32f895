#include "mvnplan/geometry/error.hpp"

#include <algorithm>
#include <utility>

namespace mvnplan::geometry {
namespace {

std::string one_line(std::string text) {
  std::replace_if(
      text.begin(), text.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  return text;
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
      source_(one_line(std::move(source))),
      place_(one_line(std::move(place))),
      problem_(one_line(std::move(problem))) {}

}  // namespace mvnplan::geometry
