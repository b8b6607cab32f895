#include "model_index.hpp"

#include <algorithm>

#include "mvnplan/planners/check.hpp"

namespace mvnplan::planners::detail {

ModelIndex::ModelIndex(const cspace::Model& model, const cspace::GridFrame& frame)
    : model_(&model), frame_(frame), side_(frame.side()), sectors_(frame.sectors), w_(frame.sector_width()) {
  require_consistent(model, frame);
}

bool ModelIndex::free(int64_t i, int64_t j, int s) const {
  if (i < 0 || j < 0 || i >= side_ || j >= side_) return false;
  const mvn::Point p{static_cast<uint32_t>(i), static_cast<uint32_t>(j), static_cast<uint32_t>(s)};
  return model_->tree.any_intersecting(mvn::Code::cell(model_->space, p));
}

void ModelIndex::free_sectors(int64_t i, int64_t j, std::vector<std::pair<int, int>>& out) const {
  out.clear();
  if (i < 0 || j < 0 || i >= side_ || j >= side_) return;
  const mvn::Point p{static_cast<uint32_t>(i), static_cast<uint32_t>(j), 0};
  const int bits[3] = {0, 0, model_->space.width(2)};
  const mvn::Code column = mvn::Code::dyadic(model_->space, p, bits);
  model_->tree.for_each_intersecting(column, [&](const mvn::Code& c, mvn::MvnTree::Value) {
    out.emplace_back(static_cast<int>(c.min(2)), static_cast<int>(c.max(2)));
  });
  std::sort(out.begin(), out.end());
}

void ModelIndex::codes_at(int64_t i, int64_t j, int s, std::vector<uint32_t>& out) const {
  if (i < 0 || j < 0 || i >= side_ || j >= side_) return;
  const mvn::Point p{static_cast<uint32_t>(i), static_cast<uint32_t>(j), static_cast<uint32_t>(s)};
  model_->tree.for_each_intersecting(mvn::Code::cell(model_->space, p),
                                     [&](const mvn::Code&, mvn::MvnTree::Value v) { out.push_back(v); });
}

}  // namespace mvnplan::planners::detail
