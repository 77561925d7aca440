// The table of metrics.csv's per-tick columns (bfsim/io/metric_columns.hpp). A new column is one
// entry here, placed where it goes in the file; its value is computed by the tick into the State.
#include "bfsim/io/metric_columns.hpp"

#include <stdexcept>

#include "bfsim/scenario/body_shape.hpp"
#include "bfsim/sim/state.hpp"

namespace bfsim {

namespace {

bool every_run(const Scenario&) { return true; }
bool with_sensing(const Scenario& sc) { return sc.sensing.present; }
bool with_obstacles(const Scenario& sc) { return has_static_bodies(sc); }

}  // namespace

const std::vector<MetricColumn>& metric_columns() {
  static const std::vector<MetricColumn> table = {
      {"error", "m", "||p - p*(t)|| over all robots", "every run", every_run,
       [](const State& s) { return s.error; }, false},
      {"min_separation", "m", "the nearest pair's centre-to-centre distance", "every run", every_run,
       [](const State& s) { return s.clearance.min_separation; }, false},
      {"min_clearance", "m", "the smallest surface-to-surface gap of any pair", "every run", every_run,
       [](const State& s) { return s.clearance.min_clearance; }, false},
      {"bearing_error", "rad", "RMS angle between measured and true bearings over the tick's readings",
       "runs with a sensing block", with_sensing, [](const State& s) { return s.sensed().bearing_error_rms; },
       false},
      {"visible_edges", "1", "readings delivered to the laws at the tick", "runs with a sensing block",
       with_sensing, [](const State& s) { return static_cast<double>(s.sensed().readings); }, true},
      {"lambda_min_sensed", "1", "lambda_min(B_ff) of the graph the tick sensed", "runs with a sensing block",
       with_sensing, [](const State& s) { return s.sensed().lambda_min_sensed; }, false},
      {"min_obstacle_clearance", "m", "the smallest surface gap of any robot to any obstacle or arena wall",
       "runs with obstacles or an arena", with_obstacles,
       [](const State& s) { return s.obstacle_clearance.min_clearance; }, false},
  };
  return table;
}

std::size_t metric_column_index(std::string_view name) {
  const auto& cols = metric_columns();
  for (std::size_t k = 0; k < cols.size(); ++k) {
    if (name == cols[k].name) return k;
  }
  throw std::out_of_range("no metrics.csv column '" + std::string(name) + "'");
}

std::vector<bool> metric_columns_present(const Scenario& sc) {
  std::vector<bool> out;
  for (const MetricColumn& c : metric_columns()) out.push_back(c.present(sc));
  return out;
}

std::string metrics_header(const Scenario& sc) {
  std::string h = "t";
  for (const MetricColumn& c : metric_columns()) {
    if (c.present(sc)) h += std::string(",") + c.name;
  }
  return h;
}

}  // namespace bfsim
