// Internal: OMPL's geometric planners by class name (src/ompl_planners.cpp).
#pragma once

#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>

#include <string>

namespace mvnplan::baselines::detail {

/// A new planner of that name, or nullptr for an unknown name.
[[nodiscard]] ompl::base::PlannerPtr make_planner(const std::string& name,
                                                  const ompl::base::SpaceInformationPtr& si);

/// Planners whose roadmap edges are used in both directions (undirected graphs).
[[nodiscard]] bool undirected_planner(const std::string& name);

}  // namespace mvnplan::baselines::detail
