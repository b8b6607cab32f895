// The one table of a run record's fields (RunRecord, results.hpp) from which runs.jsonl,
// results.csv, the runs table of results.db and the run properties of OMPL's benchmark logs
// are all written (and runs.jsonl read back), so that a field is in every file or, where a
// format cannot hold it, left out of that one on purpose (docs/bench.md "Results").
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mvnplan/harness/results.hpp"

namespace mvnplan::harness::detail {

enum class FieldType {
  Integer,  ///< int or uint64_t
  Real,     ///< double; NaN is missing (JSON null, an empty CSV cell, SQL NULL)
  Boolean,  ///< 1 or 0 (CSV, OMPL), true or false (JSON); may be missing
  Text,     ///< a string
  Enum,     ///< an integer naming an entry of OMPL's enum of the same name ("status")
  Pose,     ///< (x, y, theta): a JSON array, CSV columns NAME_x, NAME_y, NAME_theta
  Indices,  ///< a list of ints: a JSON array (missing when empty), CSV "0 4 9"
  Series,   ///< structured data only JSON holds (progress, the path)
};

/// Where a field is written (a bit set).
enum Output : unsigned { kJsonl = 1, kCsv = 2, kOmpl = 4, kAll = kJsonl | kCsv | kOmpl };

struct RecordField {
  const char* name;      ///< the runs.jsonl key and the results.csv column
  FieldType type;
  unsigned outputs;      ///< Output bits; a field left out of one says why in the table
  /// Its name as a run property of the log and column of `runs` (there spaces become
  /// underscores) where that is not `name` with spaces for underscores: OMPL's name where OMPL
  /// has one (time, solved, status, memory, solution length, solution clearance, ...).
  const char* property;
  bool robust;           ///< under runs.jsonl's "robust" object (written for robust planners only)
  /// The value; null when missing (runs.jsonl leaves a missing value out, but a real's: null).
  nlohmann::json (*get)(const RunRecord&);
  void (*set)(RunRecord&, const nlohmann::json&);  ///< reads it back from runs.jsonl (never null)
};

/// The fields in results.csv's column order.
[[nodiscard]] const std::vector<RecordField>& record_fields();
/// The fields with kOmpl, in that order: the run properties of the log and the `runs` columns.
[[nodiscard]] std::vector<const RecordField*> run_properties();
/// The property's name: `property`, else `name` with spaces for underscores.
[[nodiscard]] std::string property_name(const RecordField& f);
/// The property's type as OMPL's log and the runs table declare it (REAL, INTEGER, BOOLEAN,
/// ENUM, VARCHAR(n)).
[[nodiscard]] std::string property_type(const RecordField& f);
/// A scalar value as text in results.csv and the log: "" when missing, "%.9g" for reals.
[[nodiscard]] std::string value_text(const RecordField& f, const nlohmann::json& v);

}  // namespace mvnplan::harness::detail
