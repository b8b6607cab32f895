// The reader of OMPL benchmark logs (ompl_log.hpp).
#include "mvnplan/harness/ompl_log.hpp"

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>

#include "mvnplan/core/input_error.hpp"

namespace mvnplan::harness {
namespace {

// The lines of a file with the number of the current one, for the messages.
class Lines {
 public:
  Lines(const std::string& text, std::string file) : file_(std::move(file)) {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines_.push_back(line);
    ends_with_newline_ = text.empty() || text.back() == '\n';
  }
  [[nodiscard]] bool done() const { return next_ >= lines_.size(); }
  [[nodiscard]] const std::string& peek() const {
    if (done()) fail_at(lines_.size() + 1, "the file ends early");
    return lines_[next_];
  }
  std::string take() {
    const std::string& line = peek();
    ++next_;
    if (next_ == lines_.size() && !ends_with_newline_) fail("the last line has no line break");
    return line;
  }
  [[noreturn]] void fail(const std::string& problem) const { fail_at(next_, problem); }
  [[noreturn]] void fail_at(size_t line, const std::string& problem) const {
    throw InputError(file_, "line " + std::to_string(line), problem);
  }

 private:
  std::string file_;
  std::vector<std::string> lines_;
  size_t next_ = 0;
  bool ends_with_newline_ = true;
};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool is_integer(const std::string& s) {
  size_t i = s.size() > 1 && (s[0] == '-' || s[0] == '+') ? 1 : 0;
  if (i >= s.size()) return false;
  for (; i < s.size(); ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
  }
  return true;
}

bool is_real(const std::string& s) {
  if (s == "inf" || s == "-inf" || s == "nan") return true;
  if (s.empty() || s.find_first_of(" \t") != std::string::npos) return false;
  char* end = nullptr;
  errno = 0;
  (void)std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// "<int> SUFFIX" (e.g. "3 planners"): the number; an error otherwise.
long long counted(Lines& in, const std::string& suffix) {
  const std::string line = in.take();
  if (!ends_with(line, " " + suffix)) in.fail("expected \"N " + suffix + "\", got \"" + line + "\"");
  const std::string n = line.substr(0, line.size() - suffix.size() - 1);
  if (!is_integer(n) || n[0] == '-') in.fail("expected a count before \"" + suffix + "\", got \"" + n + "\"");
  return std::stoll(n);
}

// "<float> SUFFIX": the number.
double measured(Lines& in, const std::string& suffix) {
  const std::string line = in.take();
  if (!ends_with(line, " " + suffix)) in.fail("expected \"X " + suffix + "\", got \"" + line + "\"");
  const std::string x = line.substr(0, line.size() - suffix.size() - 1);
  if (!is_real(x)) in.fail("expected a number before \"" + suffix + "\", got \"" + x + "\"");
  return std::strtod(x.c_str(), nullptr);
}

std::string prefixed(Lines& in, const std::string& prefix) {
  const std::string line = in.take();
  if (line.rfind(prefix, 0) != 0) in.fail("expected \"" + prefix + "...\", got \"" + line + "\"");
  return line.substr(prefix.size());
}

// "<<<|" lines "|>>>".
std::string multi_line(Lines& in) {
  if (in.take() != "<<<|") in.fail("expected \"<<<|\"");
  std::string text;
  for (;;) {
    std::string line = in.take();
    if (line == "|>>>") return text;
    text.append(line);
    text.push_back('\n');
  }
}

OmplLogProperty property(Lines& in) {
  const std::string line = in.take();
  const size_t space = line.rfind(' ');
  if (space == std::string::npos || space == 0) in.fail("expected \"name TYPE\", got \"" + line + "\"");
  OmplLogProperty p{line.substr(0, space), line.substr(space + 1)};
  const bool varchar = p.type.rfind("VARCHAR(", 0) == 0 && p.type.back() == ')' &&
                       is_integer(p.type.substr(8, p.type.size() - 9));
  if (p.type != "BOOLEAN" && p.type != "INTEGER" && p.type != "REAL" && p.type != "ENUM" && p.type != "STRING" &&
      !varchar) {
    in.fail("property '" + p.name + "': unknown type " + p.type);
  }
  return p;
}

// Whether `value` is of the declared type (a missing value, "", is of every type).
void check_value(const Lines& in, const OmplLogExperiment& e, const OmplLogProperty& p, const std::string& value,
                 const std::string& where) {
  if (value.empty()) return;
  bool ok = true;
  if (p.type == "BOOLEAN") {
    ok = value == "0" || value == "1";
  } else if (p.type == "INTEGER") {
    ok = is_integer(value);
  } else if (p.type == "REAL") {
    ok = is_real(value);
  } else if (p.type == "ENUM") {
    ok = is_integer(value);
    for (const auto& en : e.enums) {
      if (ok && en.front() == p.name) ok = std::stoll(value) >= 0 && std::stoll(value) + 1 < static_cast<long long>(en.size());
    }
  } else if (p.type.rfind("VARCHAR(", 0) == 0) {
    ok = value.size() <= std::stoul(p.type.substr(8, p.type.size() - 9));
  }
  if (!ok) in.fail(where + ": property '" + p.name + "' is " + p.type + ", got \"" + value + "\"");
}

// The pieces of `text` when every piece is followed by `terminator` ("a;b;" -> a, b); nullopt
// when the last one is not.
std::optional<std::vector<std::string>> terminated_pieces(const std::string& text, const std::string& terminator) {
  std::vector<std::string> out;
  size_t from = 0;
  while (from < text.size()) {
    const size_t end = text.find(terminator, from);
    if (end == std::string::npos) return std::nullopt;
    out.push_back(text.substr(from, end - from));
    from = end + terminator.size();
  }
  return out;
}

// "v1; v2; ...; " (every value followed by "; ").
std::vector<std::string> run_values(Lines& in) {
  const std::string line = in.take();
  auto values = terminated_pieces(line, "; ");
  if (!values) in.fail("a run's values must each end with \"; \", got \"" + line + "\"");
  return std::move(*values);
}

// "a,b,;c,d,;" (every sample's values followed by ",", every sample by ";").
std::vector<std::vector<std::string>> progress_values(Lines& in, size_t per_sample) {
  const std::string line = in.take();
  const auto samples = terminated_pieces(line, ";");
  if (!samples) in.fail("a progress sample must end with \";\", got \"" + line + "\"");
  std::vector<std::vector<std::string>> out;
  for (const std::string& sample : *samples) {
    auto values = terminated_pieces(sample, ",");
    if (!values) in.fail("a progress value must end with \",\", got \"" + sample + "\"");
    if (values->size() != per_sample) {
      in.fail("a progress sample has " + std::to_string(values->size()) + " values, the properties say " +
              std::to_string(per_sample));
    }
    out.push_back(std::move(*values));
  }
  return out;
}

}  // namespace

size_t OmplLogExperiment::run_count() const {
  size_t n = 0;
  for (const auto& p : planners) n += p.runs.size();
  return n;
}

OmplLogExperiment parse_ompl_log(const std::string& text, const std::string& file) {
  Lines in(text, file);
  OmplLogExperiment e;
  if (in.peek().find(" version ") != std::string::npos && in.peek().rfind("Experiment ", 0) != 0) e.version = in.take();
  e.name = prefixed(in, "Experiment ");
  if (ends_with(in.peek(), " experiment properties")) {
    const long long n = counted(in, "experiment properties");
    for (long long i = 0; i < n; ++i) {
      std::string line = in.take();
      if (line.find('=') == std::string::npos) in.fail("expected \"name TYPE = value\", got \"" + line + "\"");
      e.experiment_properties.push_back(std::move(line));
    }
  }
  e.host = prefixed(in, "Running on ");
  e.date = prefixed(in, "Starting at ");
  e.setup = multi_line(in);
  if (in.peek() == "<<<|") e.cpuinfo = multi_line(in);
  {
    const std::string line = in.take();
    const std::string suffix = " is the random seed";
    const std::string n = ends_with(line, suffix) ? line.substr(0, line.size() - suffix.size()) : std::string();
    if (!is_integer(n) || n[0] == '-') in.fail("expected \"N is the random seed\", got \"" + line + "\"");
    e.seed = std::stoull(n);
  }
  e.time_limit_s = measured(in, "seconds per run");
  e.memory_limit_mb = measured(in, "MB per run");
  if (ends_with(in.peek(), " runs per planner")) e.runs_per_planner = static_cast<int>(counted(in, "runs per planner"));
  e.total_time_s = measured(in, "seconds spent to collect the data");
  if (ends_with(in.peek(), " enum type") || ends_with(in.peek(), " enum types")) {
    const long long n = counted(in, ends_with(in.peek(), " enum type") ? "enum type" : "enum types");
    for (long long i = 0; i < n; ++i) {
      const std::string line = in.take();
      std::vector<std::string> parts;
      size_t from = 0;
      for (size_t bar; (bar = line.find('|', from)) != std::string::npos; from = bar + 1) {
        parts.push_back(line.substr(from, bar - from));
      }
      parts.push_back(line.substr(from));
      if (parts.size() < 2 || parts.front().empty()) in.fail("expected \"name|value|...\", got \"" + line + "\"");
      e.enums.push_back(std::move(parts));
    }
  }
  const long long planners = counted(in, "planners");
  for (long long k = 0; k < planners; ++k) {
    OmplLogPlanner p;
    p.name = in.take();
    if (p.name.empty()) in.fail("a planner without a name");
    const long long common = counted(in, "common properties");
    for (long long i = 0; i < common; ++i) {
      const std::string line = in.take();
      const size_t eq = line.find(" = ");
      if (eq == std::string::npos) in.fail("expected \"name = value\", got \"" + line + "\"");
      p.common.emplace_back(line.substr(0, eq), line.substr(eq + 3));
    }
    const long long properties = counted(in, "properties for each run");
    for (long long i = 0; i < properties; ++i) p.properties.push_back(property(in));
    const long long runs = counted(in, "runs");
    for (long long i = 0; i < runs; ++i) {
      std::vector<std::string> values = run_values(in);
      const std::string where = "planner '" + p.name + "' run " + std::to_string(i);
      if (values.size() != p.properties.size()) {
        in.fail(where + ": " + std::to_string(values.size()) + " values, " + std::to_string(p.properties.size()) +
                " properties");
      }
      for (size_t j = 0; j < values.size(); ++j) check_value(in, e, p.properties[j], values[j], where);
      p.runs.push_back(std::move(values));
    }
    if (in.peek() != ".") {
      const long long n = counted(in, "progress properties for each run");
      for (long long i = 0; i < n; ++i) p.progress_properties.push_back(property(in));
      const long long progress_runs = counted(in, "runs");
      if (progress_runs != runs) {
        in.fail("planner '" + p.name + "': progress of " + std::to_string(progress_runs) + " runs, " +
                std::to_string(runs) + " runs");
      }
      for (long long i = 0; i < progress_runs; ++i) {
        auto samples = progress_values(in, p.progress_properties.size());
        for (const auto& s : samples) {
          for (size_t j = 0; j < s.size(); ++j) {
            check_value(in, e, p.progress_properties[j], s[j], "planner '" + p.name + "' progress of run " + std::to_string(i));
          }
        }
        p.progress.push_back(std::move(samples));
      }
    }
    if (in.take() != ".") in.fail("planner '" + p.name + "': expected \".\" after its data");
    e.planners.push_back(std::move(p));
  }
  if (!in.done()) in.fail("text after the experiment (OMPL's readers read one experiment per file)");
  return e;
}

OmplLogExperiment read_ompl_log(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "file", "cannot be read");
  std::stringstream s;
  s << in.rdbuf();
  return parse_ompl_log(s.str(), file);
}

}  // namespace mvnplan::harness
