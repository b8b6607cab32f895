// Polygon maps, "mvnplan-map/1" (CONTRACT.md "Maps" 1).
#include "json_util.hpp"

namespace mvnplan::geometry::detail {

Map load_json_map(const std::filesystem::path& path) {
  const std::string src = display(path);
  const Json root = parse_json(read_file(path), src);
  json_require_object(root, src, "");
  json_check_format(root, "mvnplan-map/1", src);

  std::string name = path.stem().string();
  if (const auto it = root.find("name"); it != root.end()) name = json_string(*it, src, "key 'name'");

  const Json& b = json_required(root, "bounds", src);
  if (!b.is_array() || b.size() != 4) {
    throw InputError(
        src, "key 'bounds'",
        "expected [xmin, ymin, xmax, ymax], got " +
            (b.is_array() ? "an array of " + std::to_string(b.size()) + " elements" : json_kind(b)));
  }
  Bounds bounds{json_number(b[0], src, "bounds[0]"), json_number(b[1], src, "bounds[1]"),
                json_number(b[2], src, "bounds[2]"), json_number(b[3], src, "bounds[3]")};

  const Json& obs = json_required(root, "obstacles", src);
  if (!obs.is_array()) {
    throw InputError(src, "key 'obstacles'", "expected an array of polygons, got " + json_kind(obs));
  }
  std::vector<Polygon> obstacles;
  obstacles.reserve(obs.size());
  for (std::size_t k = 0; k < obs.size(); ++k) {
    obstacles.push_back(json_polygon(obs[k], src, "obstacles[" + std::to_string(k) + "]"));
  }
  return build_polygon_map(src, std::move(name), bounds, std::move(obstacles));
}

}  // namespace mvnplan::geometry::detail
