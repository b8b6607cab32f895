// Declared parameters (params.hpp) and those of the section 7 searches.
#include "mvnplan/planners/params.hpp"
#include "mvnplan/core/number_text.hpp"

#include <charconv>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "mvnplan/planners/planners.hpp"

namespace mvnplan::planners {
namespace {

std::string number_text(double v) { return ParamSet::number_text(v); }

// The whole text as one number, or nullopt ("1e3", "-0.5"; not "1x", not "").
std::optional<double> parse_number(const std::string& text) {
  double v = 0;
  const char* end = text.data() + text.size();
  const auto res = std::from_chars(text.data(), end, v);
  if (res.ec != std::errc() || res.ptr != end) return std::nullopt;
  return v;
}

std::invalid_argument bad_value(const std::string& name, const std::string& rule, const std::string& value) {
  return std::invalid_argument(name + " must be " + rule + ", got " + (value.empty() ? std::string("nothing") : value));
}

// The rule a number parameter states (and its message says).
std::string number_rule(ParamSet::Type type, double lo, double hi) {
  const bool integer = type == ParamSet::Type::Int;
  if (std::isinf(hi)) return std::string(integer ? "an integer" : "a finite number") + " >= " + number_text(lo);
  return std::string(integer ? "an integer" : "") + (integer ? " in [" : "in [") + number_text(lo) + ", " +
         number_text(hi) + "]";
}

ParamSet::Param make_param(std::string name, ParamSet::Type type, std::string help,
                           double lo = -std::numeric_limits<double>::infinity(),
                           double hi = std::numeric_limits<double>::infinity()) {
  ParamSet::Param p;
  p.name = std::move(name);
  p.type = type;
  p.help = std::move(help);
  p.lo = lo;
  p.hi = hi;
  return p;
}

}  // namespace

std::string ParamSet::number_text(double v) { return shortest_text(v); }

std::string ParamSet::Param::range() const {
  switch (type) {
    case Type::Bool: return "0,1";
    case Type::Int:
    case Type::Double: return number_text(lo) + ":" + number_text(hi);
    case Type::Enum: {
      std::string out;
      for (const auto& c : choices) out.append(out.empty() ? "" : "|").append(c);
      return out;
    }
    case Type::Text: return "text";
  }
  return "";
}

void ParamSet::declare(Param p) {
  if (has(p.name)) throw std::logic_error("ParamSet: parameter '" + p.name + "' declared twice");
  p.default_value = p.get();
  params_.push_back(std::move(p));
}

void ParamSet::add_bool(std::string name, std::string help, std::function<bool()> get, std::function<void(bool)> set) {
  Param p = make_param(std::move(name), Type::Bool, std::move(help));
  const std::string n = p.name;
  p.set = [n, set = std::move(set)](const std::string& v) {
    if (v == "1" || v == "true") {
      set(true);
    } else if (v == "0" || v == "false") {
      set(false);
    } else {
      throw bad_value(n, "0 or 1", v);
    }
  };
  p.get = [get = std::move(get)] { return std::string(get() ? "1" : "0"); };
  declare(std::move(p));
}

void ParamSet::add_number(Type type, std::string name, std::string help, double lo, double hi,
                          std::function<double()> get, std::function<void(double)> set) {
  Param p = make_param(std::move(name), type, std::move(help), lo, hi);
  const std::string n = p.name;
  const bool integer = type == Type::Int;
  p.set = [n, type, integer, lo, hi, set = std::move(set)](const std::string& v) {
    const auto x = parse_number(v);
    if (!x || !std::isfinite(*x) || !(*x >= lo && *x <= hi) || (integer && *x != std::floor(*x))) {
      throw bad_value(n, number_rule(type, lo, hi), v);
    }
    set(*x);
  };
  p.get = [get = std::move(get)] { return number_text(get()); };
  declare(std::move(p));
}

void ParamSet::add_int(std::string name, std::string help, double lo, double hi, std::function<double()> get,
                       std::function<void(double)> set) {
  add_number(Type::Int, std::move(name), std::move(help), lo, hi, std::move(get), std::move(set));
}

void ParamSet::add_double(std::string name, std::string help, double lo, double hi, std::function<double()> get,
                          std::function<void(double)> set) {
  add_number(Type::Double, std::move(name), std::move(help), lo, hi, std::move(get), std::move(set));
}

void ParamSet::add_enum(std::string name, std::string help, std::vector<std::string> choices,
                        std::function<std::string()> get, std::function<void(const std::string&)> set) {
  Param p = make_param(std::move(name), Type::Enum, std::move(help));
  p.choices = std::move(choices);
  const std::string n = p.name;
  p.set = [n, choices = p.choices, set = std::move(set)](const std::string& v) {
    bool ok = false;
    std::string list;
    for (const auto& c : choices) {
      ok = ok || c == v;
      list.append(list.empty() ? "" : ", ").append(c);
    }
    if (!ok) throw bad_value(n, "one of " + list, v);
    set(v);
  };
  p.get = std::move(get);
  declare(std::move(p));
}

void ParamSet::add_text(std::string name, std::string help, std::function<std::string()> get,
                        std::function<void(const std::string&)> set) {
  Param p = make_param(std::move(name), Type::Text, std::move(help));
  p.set = std::move(set);
  p.get = std::move(get);
  declare(std::move(p));
}

void ParamSet::add_passthrough(std::string help, std::function<void(const std::string&, const std::string&)> set) {
  passthrough_help_ = std::move(help);
  passthrough_ = std::move(set);
}

bool ParamSet::has(std::string_view name) const {
  for (const auto& p : params_) {
    if (p.name == name) return true;
  }
  return false;
}

bool ParamSet::set(std::string_view name, const std::string& value) {
  for (const auto& p : params_) {
    if (p.name != name) continue;
    p.set(value);
    assigned_.emplace_back(p.name, p.get());
    return true;
  }
  if (!passthrough_) return false;
  passthrough_(std::string(name), value);
  assigned_.emplace_back(std::string(name), value);
  return true;
}

bool ParamSet::set(std::string_view name, double value) { return set(name, number_text(value)); }

std::string ParamSet::get(std::string_view name) const {
  for (const auto& p : params_) {
    if (p.name == name) return p.get();
  }
  for (auto it = assigned_.rbegin(); it != assigned_.rend(); ++it) {
    if (it->first == name) return it->second;
  }
  return "";
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void declare_limits(ParamSet& ps, SearchLimits& limits, bool windows) {
  if (windows) {
    ps.add_int("max_expansions", "search nodes expanded before giving up (incomplete)", 1, 1e12,
               [&limits] { return static_cast<double>(limits.max_expansions); },
               [&limits](double v) { limits.max_expansions = static_cast<std::size_t>(v); });
    ps.add_int("max_windows_per_code", "windows kept per CONFIG code (dropped ones are counted)", 1, 1e9,
               [&limits] { return static_cast<double>(limits.max_windows_per_code); },
               [&limits](double v) { limits.max_windows_per_code = static_cast<std::size_t>(v); });
    ps.add_int("max_theta_returns", "returns to a code in one run of turns on the spot (cut ones are counted)", 0, 64,
               [&limits] { return static_cast<double>(limits.max_theta_returns); },
               [&limits](double v) { limits.max_theta_returns = static_cast<std::size_t>(v); });
  }
  ps.add_double("heuristic_weight", "A* ranks nodes by g + heuristic_weight * h (weighted A* above 1)", 1, 100,
                [&limits] { return limits.heuristic_weight; }, [&limits](double v) { limits.heuristic_weight = v; });
}

void declare_flag(ParamSet& ps, const char* name, const char* help, bool& flag) {
  ps.add_bool(name, help, [&flag] { return flag; }, [&flag](bool v) { flag = v; });
}

}  // namespace

// The window search's and the turn-point layer's parameters, in the order `mvnplan planners`
// lists them; `switches`: the acceleration switches too (the options' own setter, set_parameter).

void declare_parameters(ParamSet& ps, MvnOptions& o, const MvnParamScope& scope) {
  const bool all = scope.switches;
  ps.add_double("rotation_weight", "cost of turning, cells of length per radian", 0, kInf,
                [&o] { return o.rotation_weight; }, [&o](double v) { o.rotation_weight = v; });
  ps.add_double("turn_cost", "cost of one turn, cells of length", 0, kInf, [&o] { return o.turn_cost; },
                [&o](double v) { o.turn_cost = v; });
  if (scope.turns || all) {
    ps.add_double("turn_radius", "turn-point layer and jumps: longest edge, cells", 1, kInf,
                  [&o] { return o.turn_radius; }, [&o](double v) { o.turn_radius = v; });
  }
  if ((scope.turns && scope.windows) || all) {
    declare_flag(ps, "jumps", "1: straight drives between turn points in the window search too", o.jumps);
  }
  if (all) declare_flag(ps, "turn_points", "1: the turn-point layer before the window search", o.turn_points);
  declare_flag(ps, "smooth", "1: straighten the path found (checked), 0: the raw drawing", o.smooth);
  if (scope.windows || all) {
    declare_flag(ps, "line_cost", "1: window cost = the straight line from the last turn, 0: the chain of middles",
                 o.line_cost);
    declare_flag(ps, "field_guide", "1: the search led along the distance field's descent from the start, 0: not",
                 o.field_guide);
    ps.add_double("field_guide_radius", "field_guide: half-width of the corridor, cells", 1, 4096,
                  [&o] { return o.field_guide_radius; }, [&o](double v) { o.field_guide_radius = v; });
    ps.add_double("field_guide_diameters", "field_guide: the corridor's half-width at least this many robot diameters", 0, 64,
                  [&o] { return o.field_guide_diameters; }, [&o](double v) { o.field_guide_diameters = v; });
    ps.add_double("field_guide_penalty", "field_guide: what the heuristic adds outside the corridor, cells", 0, 1e6,
                  [&o] { return o.field_guide_penalty; }, [&o](double v) { o.field_guide_penalty = v; });
  }
  declare_flag(ps, "shorten", "1: then pull it taut (turn points moved for length, strict, checked), 0: not", o.shorten);
  declare_limits(ps, o.limits, scope.windows || all);
}

void declare_parameters(ParamSet& ps, HolonomicOptions& o) {
  declare_flag(ps, "smooth", "1: straighten the path found (checked), 0: the raw drawing", o.smooth);
  declare_limits(ps, o.limits, true);
}

bool set_parameter(MvnOptions& options, std::string_view name, double value) {
  ParamSet ps;
  declare_parameters(ps, options);
  return ps.set(name, value);
}

bool set_parameter(HolonomicOptions& options, std::string_view name, double value) {
  ParamSet ps;
  declare_parameters(ps, options);
  return ps.set(name, value);
}

}  // namespace mvnplan::planners
