// The baselines' fork isolator: mvnplan::run_isolated (core/isolate.hpp) with a BaselineResult
// carried as JSON through the pipe.
#include "mvnplan/baselines/isolate.hpp"

#include <exception>
#include <string>

#include "mvnplan/core/isolate.hpp"

namespace mvnplan::baselines {

BaselineResult run_isolated(const std::function<BaselineResult()>& work, double timeout_s) {
  const IsolatedOutcome child = mvnplan::run_isolated([&]() { return to_json(work()); }, timeout_s);
  if (child.status == "ok") {
    try {
      return result_from_json(child.payload);
    } catch (const std::exception& e) {
      BaselineResult r;
      r.status = "crashed";
      r.detail = "unreadable result from the child: ";
      r.detail.append(e.what());
      return r;
    }
  }
  BaselineResult r;
  r.status = child.status;
  r.detail = child.detail;
  return r;
}

}  // namespace mvnplan::baselines
