#include "mvnplan/planners/cache.hpp"

#include <chrono>

#include "cache_data.hpp"

namespace mvnplan::planners {

ModelCache::ModelCache(const cspace::Model& model, const cspace::GridFrame& frame) {
  const auto t0 = std::chrono::steady_clock::now();
  data_ = std::make_unique<detail::CacheData>(model, frame);
  build_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
ModelCache::~ModelCache() = default;
ModelCache::ModelCache(ModelCache&&) noexcept = default;
ModelCache& ModelCache::operator=(ModelCache&&) noexcept = default;

const cspace::Model& ModelCache::model() const { return data_->model(); }
const cspace::GridFrame& ModelCache::frame() const { return data_->index().frame(); }
std::size_t ModelCache::bytes() const { return data_->bytes(); }
std::size_t ModelCache::turn_points() const { return data_->full_codes(); }
bool ModelCache::sectors_free(int64_t i, int64_t j, int64_t s_lo, int64_t s_hi) const {
  return data_->free_range(i, j, s_lo, s_hi);
}

void ModelCache::blocked_in_row(int64_t j, int64_t i0, int64_t i1, int64_t s_lo, int64_t s_hi,
                                std::vector<std::pair<int, int>>& blocked) const {
  data_->blocked_in_row(j, i0, i1, s_lo, s_hi, blocked);
}

}  // namespace mvnplan::planners
