// OMPL's geometric planners by name: the one translation unit that includes their headers.
#include "ompl_planners.hpp"

#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/est/ProjEST.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/pdst/PDST.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/prm/SPARS.h>
#include <ompl/geometric/planners/prm/SPARStwo.h>
#include <ompl/geometric/planners/rlrt/BiRLRT.h>
#include <ompl/geometric/planners/rlrt/RLRT.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/LazyLBTRRT.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTXstatic.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/SORRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/sst/SST.h>
#include <ompl/geometric/planners/stride/STRIDE.h>

#include <algorithm>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "mvnplan/baselines/baselines.hpp"

namespace mvnplan::baselines {

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Factory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

template <class P>
Factory make() {
  return [](const ob::SpaceInformationPtr& si) { return std::make_shared<P>(si); };
}

const std::map<std::string, Factory>& factories() {
  static const std::map<std::string, Factory> table = {
      // The five of issue 6.
      {"RRTConnect", make<og::RRTConnect>()},
      {"RRTstar", make<og::RRTstar>()},
      {"BITstar", make<og::BITstar>()},
      {"PRMstar", make<og::PRMstar>()},
      {"BFMT", make<og::BFMT>()},
      // Every other installed geometric planner that needs nothing beyond the space.
      {"RRT", make<og::RRT>()},
      {"RRTsharp", make<og::RRTsharp>()},
      {"RRTXstatic", make<og::RRTXstatic>()},
      {"InformedRRTstar", make<og::InformedRRTstar>()},
      {"SORRTstar", make<og::SORRTstar>()},
      {"LBTRRT", make<og::LBTRRT>()},
      {"LazyLBTRRT", make<og::LazyLBTRRT>()},
      {"LazyRRT", make<og::LazyRRT>()},
      {"TRRT", make<og::TRRT>()},
      {"BiTRRT", make<og::BiTRRT>()},
      {"PRM", make<og::PRM>()},
      {"LazyPRM", make<og::LazyPRM>()},
      {"LazyPRMstar", make<og::LazyPRMstar>()},
      {"SPARS", make<og::SPARS>()},
      {"SPARStwo", make<og::SPARStwo>()},
      {"FMT", make<og::FMT>()},
      {"ABITstar", make<og::ABITstar>()},
      {"AITstar", make<og::AITstar>()},
      {"EST", make<og::EST>()},
      {"BiEST", make<og::BiEST>()},
      {"ProjEST", make<og::ProjEST>()},
      {"KPIECE1", make<og::KPIECE1>()},
      {"BKPIECE1", make<og::BKPIECE1>()},
      {"LBKPIECE1", make<og::LBKPIECE1>()},
      {"SBL", make<og::SBL>()},
      {"STRIDE", make<og::STRIDE>()},
      {"PDST", make<og::PDST>()},
      {"SST", make<og::SST>()},
      {"RLRT", make<og::RLRT>()},
      {"BiRLRT", make<og::BiRLRT>()},
  };
  return table;
}

}  // namespace

const std::vector<std::string>& planner_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v = {"RRTConnect", "RRTstar", "BITstar", "PRMstar", "BFMT"};
    for (const auto& [name, f] : factories()) {
      if (std::find(v.begin(), v.end(), name) == v.end()) v.push_back(name);
    }
    return v;
  }();
  return names;
}

namespace detail {

ob::PlannerPtr make_planner(const std::string& name, const ob::SpaceInformationPtr& si) {
  const auto it = factories().find(name);
  return it == factories().end() ? nullptr : it->second(si);
}

bool undirected_planner(const std::string& name) {
  return name == "PRM" || name == "PRMstar" || name == "LazyPRM" || name == "LazyPRMstar" ||
         name == "SPARS" || name == "SPARStwo";
}

}  // namespace detail
}  // namespace mvnplan::baselines
