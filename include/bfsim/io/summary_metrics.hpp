// The run-level metrics, in one table: what summary.json holds under these names, what a sweep
// writes per run (results.csv, in table order) and which of them it aggregates per grid point
// (aggregate.csv and aggregate.md: n, mean, 95 % interval, median, min, max). A new run-level
// metric is one entry in src/io/summary_metrics.cpp plus the code that measures it (a Summary
// field); `present` keeps it out of the runs it means nothing for.
#pragma once

#include <optional>
#include <vector>

namespace bfsim {

struct Model;
struct Scenario;
struct Summary;

enum class SummaryMetricKind { real, count, flag };  // sweeps: num10 text, an integer, 1 / 0

struct SummaryMetric {
  const char* name;
  SummaryMetricKind kind;
  bool in_summary_json;  // a summary.json key of this name (false: a sweep column derived for it)
  bool aggregated;       // aggregated per grid point by sweeps (false: only in results.csv)
  // Whether a run of `sc` has the metric: if not, summary.json has no key and the sweep's cell is
  // empty (results.csv keeps one set of columns for every sweep).
  bool (*present)(const Scenario& sc);
  // The run's value; none when undefined for it (summary.json null, an empty sweep cell).
  std::optional<double> (*value)(const Model& m, const Summary& s);
};

// In results.csv's order.
const std::vector<SummaryMetric>& summary_metrics();

}  // namespace bfsim
