#include "process.hpp"

#include <cmath>
#include <cstring>
#include <fstream>

namespace mvnplan::harness::detail {
namespace {

double status_field_mib(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const size_t n = std::strlen(key);
  while (std::getline(in, line)) {
    if (line.compare(0, n, key) == 0) return std::stod(line.substr(n)) / 1024.0;  // kB
  }
  return std::nan("");
}

}  // namespace

double rss_mib() { return status_field_mib("VmRSS:"); }
double peak_rss_mib() { return status_field_mib("VmHWM:"); }

bool reset_peak_rss() {
  std::ofstream out("/proc/self/clear_refs");
  if (!out) return false;
  out << "5";
  out.flush();
  return static_cast<bool>(out);
}

}  // namespace mvnplan::harness::detail
