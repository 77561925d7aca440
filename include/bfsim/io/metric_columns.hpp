// The per-tick columns of metrics.csv, in one table: each column's name, unit, meaning, when a
// run has it and how its value is read from the tick's State. The recorder writes the header and
// the rows from it, the run-folder reader reads the columns by name from it, and Python's run and
// load_run expose every column of it by name, so a new per-tick metric is one entry in
// src/io/metric_columns.cpp plus the code that computes its value in the tick.
// metrics.csv is `t` (the tick's time, [s]) and then every column present for the run, in table
// order.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace bfsim {

struct Scenario;
class State;

struct MetricColumn {
  const char* name;
  const char* unit;  // "m", "rad", "1" (a count), "m^2/m^2"...: for the docs and Python
  const char* doc;
  const char* when;  // when a run has the column, in words ("every run", "runs with a sensing block")
  bool (*present)(const Scenario& sc);  // whether a run of `sc` has the column (the same test as `when`)
  double (*value)(const State& s);      // its value at the tick `s` just took
  bool integer;                         // written as an integer (a count), not as a real number
};

// Every column after t, in file order.
const std::vector<MetricColumn>& metric_columns();
// The index of the column `name` in metric_columns(); std::out_of_range when there is none.
std::size_t metric_column_index(std::string_view name);
// Whether a run of `sc` has column k of metric_columns().
std::vector<bool> metric_columns_present(const Scenario& sc);
// metrics.csv's header line (no newline) for a run of `sc`: "t,error,...".
std::string metrics_header(const Scenario& sc);

}  // namespace bfsim
