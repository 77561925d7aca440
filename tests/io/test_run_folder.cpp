// Reading a run folder back: complete runs load, incomplete or torn ones are refused by name.
#include <catch2/catch.hpp>

#include "bfsim/app/run.hpp"
#include "bfsim/io/run_folder.hpp"
#include "bfsim/core/error.hpp"
#include "support.hpp"

using namespace bfsim;

namespace {
std::filesystem::path record_paper(const test::TempDir& dir, const std::vector<Override>& sets) {
  const Model m = make_model(load_scenario(test::source_path("scenarios/paper_square.yaml"), sets));
  RunOptions ro;
  ro.out = dir.path() / m.scenario.name;
  (void)run_scenario(m, ro);
  return ro.out;
}
}  // namespace

TEST_CASE("load_run reads what the recorder wrote", "[run_folder]") {
  test::TempDir dir;
  const auto run = record_paper(dir, {{"duration=1"}});
  const RecordedRun r = load_run(run);
  CHECK(r.scenario.name == "paper_square");
  CHECK(r.t.size() == 101);
  CHECK(r.metric_t.size() == 101);
  CHECK(r.p_W.front()[2] == r.scenario.robots[2].start_W);
  CHECK(r.end_time() == Approx(1.0));
  // Interpolation between records.
  const auto mid = r.positions_at(0.005);
  CHECK((mid[2] - 0.5 * (r.p_W[0][2] + r.p_W[1][2])).norm() < 1e-12);
  CHECK(r.metric_index(0.5) == 50);
}

TEST_CASE("load_run rejects folders that are not complete runs", "[renderer]") {
  test::TempDir dir;
  CHECK_THROWS_AS(load_run(dir.path()), InputError);
  const auto run = record_paper(dir, {{"duration=1"}});
  // A torn trajectory (last record incomplete) is refused with the file and line.
  std::string traj = test::read_text(run / "trajectory.csv");
  traj.resize(traj.rfind('\n', traj.size() - 2) + 1);
  dir.write("paper_square/trajectory.csv", traj);
  try {
    load_run(run);
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("trajectory.csv") != std::string::npos);
    CHECK(std::string(e.what()).find("rows missing") != std::string::npos);
  }
}
