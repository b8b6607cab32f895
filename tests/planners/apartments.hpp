// The generated apartments' queries (data/generated/queries.json) and the project's independent
// checker (tools/check_path.py, docs/checker.md), shared by the planners' tests.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/geometry/geometry.hpp"
#include "mvnplan/planners/planners.hpp"
#include "mvnplan/planners/types.hpp"
#include "mvnplan/validation/exact.hpp"
#include "mvnplan/validation/path_file.hpp"

namespace mvnplan::planners::testing {

inline const std::string kDataDir = std::string(MVNPLAN_SOURCE_DIR) + "/data";

struct ApartmentQueries {
  std::string name;      ///< apartment_00, ...
  std::string map_file;  ///< data/generated/NAME.json
  std::vector<std::pair<Pose, Pose>> queries;  ///< start, goal
};

/// Every map of data/generated/queries.json with its queries, in the file's order.
inline std::vector<ApartmentQueries> generated_apartments() {
  std::ifstream f(kDataDir + "/generated/queries.json");
  const nlohmann::json doc = nlohmann::json::parse(f);
  auto pose = [](const nlohmann::json& p) { return Pose{p[0].get<double>(), p[1].get<double>(), p[2].get<double>()}; };
  std::vector<ApartmentQueries> out;
  for (const auto& [name, list] : doc.items()) {
    ApartmentQueries a{name, kDataDir + "/generated/" + name + ".json", {}};
    for (const auto& item : list) a.queries.emplace_back(pose(item[0]), pose(item[1]));
    out.push_back(std::move(a));
  }
  return out;
}

/// One query of a generated apartment, with the models of the benchmarks (0.05 m cells, 64
/// sectors) and the exact checker; `who` names it in messages, `tag` in file names.
struct ApartmentQuery {
  const ApartmentQueries& apartment;
  std::string who, tag;
  const cspace::BuiltModel& built;
  const ModelCache& cache;
  const validation::ExactWorld& world;
  Pose start, goal;
};

/// Calls fn(const ApartmentQuery&) for every query of generated_apartments(), in order.
template <class Fn>
void for_each_apartment_query(const geometry::Robot& robot, Fn&& fn) {
  for (const ApartmentQueries& apartment : generated_apartments()) {
    const geometry::Map map = geometry::Map::load(apartment.map_file);
    const cspace::BuiltModel built = cspace::build_model(map, robot, {.sectors = 64, .resolution = 0.05});
    const ModelCache cache(built.model, built.frame);
    const validation::ExactWorld world(map, robot);
    int q = 0;
    for (const auto& [start, goal] : apartment.queries) {
      const std::string who = apartment.name + " query " + std::to_string(q++);
      fn(ApartmentQuery{apartment, who, apartment.name + "_" + std::to_string(q), built, cache, world, start, goal});
    }
  }
}

/// The independent checker on the path (written to a temporary path file) against the map and
/// the wheelchair: true when it accepts it.
inline bool independent_check(const std::string& map_file, const std::vector<Pose>& poses, const std::string& tag) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("mvnplan_planners_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path path_file = dir / (tag + ".json");
  {
    validation::PathDoc doc;
    doc.poses = poses;
    std::ofstream(path_file) << validation::path_file_json(doc, true);
  }
  const std::string cmd = std::string(MVNPLAN_CHECKER) + " --map " + map_file + " --robot " + kDataDir +
                          "/wheelchair.json --path " + path_file.string() + " > /dev/null 2>&1";
  const int raw = std::system(cmd.c_str());
  fs::remove(path_file);
  return WIFEXITED(raw) && WEXITSTATUS(raw) == 0;
}

}  // namespace mvnplan::planners::testing
