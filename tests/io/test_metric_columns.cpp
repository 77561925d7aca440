// metrics.csv's columns as one table (bfsim/io/metric_columns.hpp): the recorder's header and rows
// come from it, the reader reads every column of it by name, and a missing column is located.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include "bfsim/app/run.hpp"
#include "bfsim/core/error.hpp"
#include "bfsim/io/metric_columns.hpp"
#include "bfsim/io/run_folder.hpp"
#include "support.hpp"

using namespace bfsim;

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string f; std::getline(s, f, ',');) out.push_back(f);
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

std::filesystem::path record(const test::TempDir& dir, const char* scenario) {
  const Model m = make_model(load_scenario(test::source_path(scenario), {{"duration=0.5"}}));
  RunOptions ro;
  ro.out = dir.path() / m.scenario.name;
  (void)run_scenario(m, ro);
  return ro.out;
}

// The InputError load_run throws for the folder, or a failure.
InputError load_error(const std::filesystem::path& run) {
  try {
    (void)load_run(run);
  } catch (const InputError& e) {
    return e;
  }
  FAIL("expected an InputError");
  throw std::logic_error("not reached");
}

// metrics.csv with its columns rearranged: `keep` lists the header's names to write, in order.
void rewrite_metrics(const std::filesystem::path& run, const std::vector<std::string>& keep) {
  const auto rows = lines(test::read_text(run / "metrics.csv"));
  const auto head = split(rows[0]);
  std::string out;
  for (const auto& row : rows) {
    const auto f = split(row);
    std::string line;
    for (const auto& name : keep) {
      const auto at = static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin());
      line += (line.empty() ? "" : ",") + (at < f.size() ? f[at] : name);
    }
    out += line + "\n";
  }
  std::ofstream(run / "metrics.csv", std::ios::binary | std::ios::trunc) << out;
}

}  // namespace

TEST_CASE("metric column names are unique, documented, and the headers are the files' as before", "[metric_columns]") {
  std::set<std::string> names{"t"};
  for (const MetricColumn& c : metric_columns()) {
    CHECK(names.insert(c.name).second);
    CHECK(std::string(c.unit).size() > 0);
    CHECK(std::string(c.doc).size() > 0);
    CHECK(std::string(c.when).size() > 0);
    CHECK(metric_columns()[metric_column_index(c.name)].name == std::string(c.name));
  }
  CHECK_THROWS_AS(metric_column_index("no_such_column"), std::out_of_range);
  const Scenario plain = load_scenario(test::source_path("scenarios/paper_square.yaml"));
  const Scenario sensed = load_scenario(test::source_path("scenarios/paper_camera.yaml"));
  CHECK(metrics_header(plain) == "t,error,min_separation,min_clearance");
  CHECK(metrics_header(sensed) ==
        "t,error,min_separation,min_clearance,bearing_error,visible_edges,lambda_min_sensed");
}

TEST_CASE("the reader reads every table column of a recorded run, by name", "[metric_columns]") {
  test::TempDir dir;
  for (const char* scenario : {"scenarios/paper_square.yaml", "scenarios/paper_camera.yaml"}) {
    INFO(scenario);
    const auto run = record(dir, scenario);
    const RecordedRun r = load_run(run);
    const auto rows = lines(test::read_text(run / "metrics.csv"));
    const auto head = split(rows[0]);
    REQUIRE(r.metric_t.size() == rows.size() - 1);
    const std::vector<bool> present = metric_columns_present(r.scenario);
    std::size_t seen = 1;  // t
    for (std::size_t k = 0; k < metric_columns().size(); ++k) {
      const char* name = metric_columns()[k].name;
      INFO(name);
      const auto at = static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin());
      CHECK((at < head.size()) == present[k]);  // the recorder wrote exactly the run's columns
      if (!present[k]) {
        CHECK(r.metric(name).empty());
        continue;
      }
      ++seen;
      const std::vector<double>& v = r.metric(name);
      REQUIRE(v.size() == r.metric_t.size());
      for (std::size_t i = 0; i < v.size(); ++i) CHECK(v[i] == std::stod(split(rows[i + 1])[at]));
    }
    CHECK(seen == head.size());  // no column the table does not know
  }
}

TEST_CASE("metrics.csv columns in another order are read by their names", "[metric_columns]") {
  test::TempDir dir;
  const auto run = record(dir, "scenarios/paper_camera.yaml");
  const RecordedRun before = load_run(run);
  rewrite_metrics(run, {"t", "visible_edges", "min_clearance", "error", "lambda_min_sensed", "bearing_error",
                        "min_separation"});
  const RecordedRun after = load_run(run);
  for (const MetricColumn& c : metric_columns()) CHECK(after.metric(c.name) == before.metric(c.name));
  CHECK(after.metric("visible_edges").back() > 0);  // a count, not a clearance: the names were followed
}

TEST_CASE("a metrics.csv column the run has, missing, is refused naming the file, line and column", "[metric_columns]") {
  test::TempDir dir;
  const auto run = record(dir, "scenarios/paper_camera.yaml");
  rewrite_metrics(run, {"t", "error", "min_separation", "min_clearance", "bearing_error", "lambda_min_sensed"});
  const InputError e = load_error(run);
  CHECK(e.where().file == (run / "metrics.csv").string());
  CHECK(e.where().line == 1);
  CHECK(e.field() == "visible_edges");
  CHECK(e.problem().find("runs with a sensing block") != std::string::npos);
  // A column the table does not know: located at its position in the header.
  rewrite_metrics(run, {"t", "error", "min_separation", "min_clearance", "bearing_error", "visible_edges",
                        "lambda_min_sensed", "speed"});
  const InputError u = load_error(run);
  CHECK(u.where().line == 1);
  CHECK(u.where().column == 8);
  CHECK(u.field() == "speed");
  // The same column twice.
  rewrite_metrics(run, {"t", "error", "error", "min_separation", "min_clearance", "bearing_error",
                        "visible_edges", "lambda_min_sensed"});
  CHECK(load_error(run).where().column == 3);
}
