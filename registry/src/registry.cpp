#include "mvnplan/registry/registry.hpp"

#include "mvnplan/baselines/registry.hpp"
#include "mvnplan/robust/registry.hpp"

namespace mvnplan {

const planners::Registry& planner_registry() {
  static const planners::Registry registry = [] {
    planners::Registry r;
    planners::add_catalog_planners(r);  // mvn, mvn+refine, turn-points, ..., mvn-holonomic
    robust::add_planners(r);            // mvn-robust, mvn-robust-paper
    baselines::add_planners(r);         // ompl, grid-lower-bound
    return r;
  }();
  return registry;
}

}  // namespace mvnplan
