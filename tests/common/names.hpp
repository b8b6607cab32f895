// Test names for suites parametrised by a map file: the file's stem, with every character that
// is not a letter or a digit turned into '_' (GoogleTest names allow nothing else).
#pragma once

#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <string>

namespace mvnplan::testing_names {

inline std::string map_stem(const ::testing::TestParamInfo<const char*>& info) {
  std::string n = std::filesystem::path(info.param).stem().string();
  for (char& c : n) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return n;
}

}  // namespace mvnplan::testing_names
