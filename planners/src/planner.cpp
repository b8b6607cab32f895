// The planner interface (planner.hpp): declared parameters, the workspace, the registry.
#include "mvnplan/planners/planner.hpp"

#include <chrono>
#include <stdexcept>

namespace mvnplan::planners {
Workspace::Workspace(geometry::Map map, geometry::Robot robot, cspace::ModelOptions model_options)
    : map_(std::move(map)), robot_(std::move(robot)), model_options_(model_options) {}

Workspace::~Workspace() = default;

const cspace::BuiltModel& Workspace::model() {
  if (!built_) {
    const auto t0 = std::chrono::steady_clock::now();
    built_ = std::make_shared<const cspace::BuiltModel>(cspace::build_model(map_, robot_, model_options_));
    own_cache_ = std::make_unique<ModelCache>(built_->model, built_->frame);
    cache_ = own_cache_.get();
    model_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  return *built_;
}

const ModelCache& Workspace::cache() {
  (void)model();
  if (cache_ == nullptr) {
    own_cache_ = std::make_unique<ModelCache>(built_->model, built_->frame);
    cache_ = own_cache_.get();
  }
  return *cache_;
}

void Workspace::use_model(std::shared_ptr<const cspace::BuiltModel> built, const ModelCache* cache, double model_ms) {
  built_ = std::move(built);
  own_cache_.reset();
  cache_ = cache;
  model_ms_ = model_ms;
}

std::shared_ptr<const cspace::BuiltModel> Workspace::shared_model() {
  (void)model();
  return built_;
}

void Registry::add(Entry entry) {
  if (find(entry.name) != nullptr) throw std::logic_error("Registry: planner '" + entry.name + "' added twice");
  entries_.push_back(std::move(entry));
}

const Registry::Entry* Registry::find(std::string_view name) const {
  for (const auto& e : entries_) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

std::unique_ptr<Planner> Registry::make(std::string_view name) const {
  const Entry* e = find(name);
  return e == nullptr ? nullptr : e->make();
}

std::string Registry::names() const {
  std::string out;
  for (const auto& e : entries_) out.append(out.empty() ? "" : ", ").append(e.name);
  return out;
}

}  // namespace mvnplan::planners
