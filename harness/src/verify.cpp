// `mvnplan bench-report --verify`: every CONTRACT path of a results folder through the
// project's independent checker (tools/check_path.py, docs/checker.md), its verdict set against
// the harness's own exact check of the same run (verify.hpp).
#include "mvnplan/harness/verify.hpp"

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "mvnplan/geometry/error.hpp"
#include "mvnplan/harness/results.hpp"

namespace mvnplan::harness {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// Runs `command`, returns its standard output and exit status (-1: not run or killed).
std::pair<std::string, int> capture(const std::string& command) {
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return {out, -1};
  char buf[4096];
  size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  const int raw = ::pclose(pipe);
  return {out, WIFEXITED(raw) ? WEXITSTATUS(raw) : -1};
}

}  // namespace

std::filesystem::path default_checker() { return MVNPLAN_DEFAULT_CHECKER; }

VerifySummary verify_results(const VerifyOptions& o) {
  RunMeta meta;
  std::vector<RunRecord> records;
  read_results(o.results, meta, records);
  if (!fs::exists(o.checker)) {
    throw geometry::InputError(o.checker.string(), "checker", "the independent checker is not there");
  }
  std::map<std::string, const json*> maps;
  for (const auto& m : meta.maps) maps[m.at("name").get<std::string>()] = &m;

  // The paths of each map in one call of the checker (it reads the map once).
  std::map<std::string, std::vector<const RunRecord*>> by_map;
  VerifySummary summary;
  for (const auto& r : records) {
    if (r.path.empty() || r.reference) continue;
    if (!r.contract_path) {
      ++summary.skipped_curves;
      continue;
    }
    if (!fs::exists(o.results / path_file_name(r))) {
      throw geometry::InputError((o.results / path_file_name(r)).string(), "file",
                                 "missing: the results folder holds no path files (written by mvnplan bench since "
                                 "the paths are kept; run the suite again)");
    }
    by_map[r.map].push_back(&r);
  }
  for (const auto& [map, runs] : by_map) {
    const auto it = maps.find(map);
    if (it == maps.end()) throw geometry::InputError((o.results / "meta.json").string(), "maps", "no map '" + map + "'");
    const json& m = *it->second;
    const fs::path list = o.results / ("verify_" + map + ".list");
    {
      std::ofstream out(list);
      for (const RunRecord* r : runs) out << (o.results / path_file_name(*r)).string() << "\n";
      if (!out) throw geometry::InputError(list.string(), "file", "cannot be written");
    }
    std::ostringstream cmd;
    cmd << "/usr/bin/python3 " << quoted(o.checker.string()) << " --map " << quoted(m.at("file").get<std::string>())
        << " --robot " << quoted(m.at("robot_file").get<std::string>()) << " --cell " << m.value("cell_size", 1.0)
        << " --paths-from " << quoted(list.string());
    if (o.mc_runs > 0) cmd << " --mc " << o.mc_runs;
    cmd << " 2>&1";
    const auto [text, status] = capture(cmd.str());
    std::error_code ec;
    fs::remove(list, ec);
    std::istringstream lines(text);
    std::string line;
    size_t k = 0;
    while (std::getline(lines, line) && k < runs.size()) {
      if (line.empty() || line.front() != '{') continue;
      const RunRecord& r = *runs[k++];
      VerifiedPath v;
      v.file = path_file_name(r);
      v.map = r.map;
      v.planner = r.planner;
      v.query = r.query;
      v.run = r.run;
      v.ours_valid = r.valid_exact;
      try {
        const json j = json::parse(line);
        v.checker_valid = j.value("valid", false);
        if (j.contains("error")) v.checker_error = j.at("error").get<std::string>();
        if (j.contains("monte_carlo")) {
          const json& mc = j.at("monte_carlo");
          v.checker_mc_rate = mc.value("rate", kNaN);
          v.ours_mc_rate = r.mc_rate;
        }
      } catch (const json::exception& e) {
        v.checker_error = std::string("unreadable checker output: ") + e.what();
      }
      ++summary.checked;
      if (v.checker_valid == v.ours_valid) {
        ++summary.agreed;
      } else {
        summary.disagreements.push_back(v);
      }
    }
    if (k != runs.size()) {
      throw geometry::InputError(o.checker.string(), "output",
                                 "answered " + std::to_string(k) + " of " + std::to_string(runs.size()) +
                                     " paths of map '" + map + "' (exit " + std::to_string(status) + "): " +
                                     text.substr(0, 300));
    }
  }
  return summary;
}

std::string verify_markdown(const VerifySummary& s, const std::string& checker) {
  std::ostringstream md;
  md << "Every CONTRACT path of the results (`paths/`) through the independent checker `" << checker
     << "` (Shapely; docs/checker.md), against the harness's exact check of the same run: " << s.checked
     << " paths checked, " << s.agreed << " verdicts agree, " << s.disagreements.size() << " disagree";
  if (s.skipped_curves > 0) {
    md << "; " << s.skipped_curves << " curve paths (Reeds-Shepp, Dubins) are not CONTRACT paths and are left out";
  }
  md << ".\n";
  if (!s.disagreements.empty()) {
    md << "\n| path | harness | checker | checker's reason |\n|---|---|---|---|\n";
    for (const auto& v : s.disagreements) {
      md << "| `" << v.file << "` | " << (v.ours_valid ? "valid" : "invalid") << " | "
         << (v.checker_valid ? "valid" : "invalid") << " | " << v.checker_error << " |\n";
    }
  }
  return md.str();
}

}  // namespace mvnplan::harness
