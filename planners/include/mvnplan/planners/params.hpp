// Declared parameters (OMPL's ParamSet and declareParam are the model): each parameter of a
// planner is declared once with its name, type, range, default, setter and getter, so the range
// `mvnplan planners` advertises is the range the setter checks. The parameters of the section 7
// searches (MvnOptions, HolonomicOptions) are declared here; planner.hpp gives every planner a
// ParamSet.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mvnplan::planners {

struct MvnOptions;
struct HolonomicOptions;

/// A planner's parameters, each declared once: name, type, range, default, setter, getter.
/// Values travel as text ("0.5", "1", "true", "RRTConnect") as in OMPL's ParamSet; set() parses
/// by the declared type and checks the range before calling the setter.
class ParamSet {
 public:
  enum class Type { Bool, Int, Double, Enum, Text };
  struct Param {
    std::string name;
    Type type = Type::Double;
    std::string help;
    double lo = -std::numeric_limits<double>::infinity();  ///< Int and Double: the range
    double hi = std::numeric_limits<double>::infinity();
    std::vector<std::string> choices;  ///< Enum: the values it takes
    std::string default_value;         ///< the value when the planner is made
    std::function<void(const std::string&)> set;  ///< gets a value already checked
    std::function<std::string()> get;
    /// The range as `mvnplan planners` prints it: "0:1e6", "0,1", "a|b|c", "text".
    [[nodiscard]] std::string range() const;
  };

  /// Declarations. Getters read, setters write the planner's own options.
  void add_bool(std::string name, std::string help, std::function<bool()> get, std::function<void(bool)> set);
  void add_int(std::string name, std::string help, double lo, double hi, std::function<double()> get,
               std::function<void(double)> set);
  void add_double(std::string name, std::string help, double lo, double hi, std::function<double()> get,
                  std::function<void(double)> set);
  void add_enum(std::string name, std::string help, std::vector<std::string> choices,
                std::function<std::string()> get, std::function<void(const std::string&)> set);
  void add_text(std::string name, std::string help, std::function<std::string()> get,
                std::function<void(const std::string&)> set);
  /// Names not declared go to `set` (OMPL's own per-algorithm parameters, which OMPL checks);
  /// `help` says so in the listing.
  void add_passthrough(std::string help, std::function<void(const std::string&, const std::string&)> set);

  /// The shortest text that reads back as `v` ("0.05", "-1", "1e+12", "nan").
  [[nodiscard]] static std::string number_text(double v);

  [[nodiscard]] bool has(std::string_view name) const;
  /// Sets `name` to `value`. Returns false when the planner has no parameter of that name.
  /// Throws std::invalid_argument("NAME must be ..., got VALUE") when the value does not parse
  /// or is out of range (no flag or file named: the caller adds where the value came from).
  bool set(std::string_view name, const std::string& value);
  bool set(std::string_view name, double value);
  [[nodiscard]] std::string get(std::string_view name) const;
  [[nodiscard]] const std::vector<Param>& params() const { return params_; }
  [[nodiscard]] const std::string& passthrough_help() const { return passthrough_help_; }
  /// The parameters set since the planner was made, in order, as (name, value) (OMPL's
  /// benchmark log records them as planner properties).
  [[nodiscard]] const std::vector<std::pair<std::string, std::string>>& assigned() const { return assigned_; }

 private:
  void declare(Param p);
  void add_number(Type type, std::string name, std::string help, double lo, double hi, std::function<double()> get,
                  std::function<void(double)> set);
  std::vector<Param> params_;
  std::function<void(const std::string&, const std::string&)> passthrough_;
  std::string passthrough_help_;
  std::vector<std::pair<std::string, std::string>> assigned_;
};

/// Which MvnOptions parameters a planner has: `turns` the turn-point layer's (turn_radius, and
/// jumps with `windows`), `windows` the window search's limits, `switches` the acceleration
/// switches themselves (turn_points, jumps: only the options' own setter has them).
struct MvnParamScope {
  bool turns = true, windows = true, switches = true;
};
/// Declares the options' parameters in `params` (setters write `options`, which must outlive it).
void declare_parameters(ParamSet& params, MvnOptions& options, const MvnParamScope& scope = {});
void declare_parameters(ParamSet& params, HolonomicOptions& options);

}  // namespace mvnplan::planners
