// SourceMap (src/scenario/source_map.cpp): where each field was read. Noting only appends; a
// lookup finds the first site recorded for the path.
#include <catch2/catch.hpp>
#include <string>

#include "bfsim/app/generate.hpp"
#include "bfsim/scenario/scenario.hpp"

using namespace bfsim;

TEST_CASE("SourceMap: the first location noted for a path wins; other paths are not found",
          "[scenario][source_map]") {
  SourceMap m;
  CHECK(m.empty());
  CHECK_FALSE(m.find("controller.T"));
  m.note("controller.T", "a.yaml", 4, 6);
  m.note("controller.Tx", "a.yaml", 5, 6);
  m.note("controller.T", "--set 'controller.T=3'", 1, 14);  // a second site for the same path
  m.note("controller", "a.yaml", 3, 1);
  CHECK(m.size() == 4);
  const auto t = m.find("controller.T");
  REQUIRE(t);
  CHECK(t->file == "a.yaml");
  CHECK(t->line == 4);
  CHECK(t->column == 6);
  CHECK(m.find("controller.Tx")->line == 5);
  CHECK(m.find("controller")->column == 1);
  CHECK(m.has("controller"));
  CHECK_FALSE(m.has("controller.T "));
  CHECK_FALSE(m.has("controller.a"));
  CHECK_FALSE(m.has(""));
  // The --set file name is kept for a path first noted there.
  m.note(std::string("sensing.range"), Location{"--set 'sensing.range=2'", 1, 15});
  CHECK(m.find("sensing.range")->file == "--set 'sensing.range=2'");
  // A copy answers alike.
  const SourceMap copy = m;
  CHECK(copy.find("controller.T")->line == 4);
  CHECK(copy.find("sensing.range")->column == 15);
}

TEST_CASE("SourceMap of a read 2 000-robot lattice: every robot's fields, first and last",
          "[scenario][source_map]") {
  GenerateOptions g;
  g.robots = 2000;  // read on two threads: the second half's notes are replayed after the first's
  const std::string text = generate_scenario(g);
  const Scenario sc = parse_scenario(text, "lattice.yaml");
  REQUIRE(sc.n() == 2000);
  const std::string first = "robots." + sc.robots.front().name + ".start[1]";
  std::size_t k = sc.robots.size() - 1;
  while (sc.robots[k].role != Role::follower) --k;  // a leader's target is not written
  const std::string last = "robots." + sc.robots[k].name + ".target";
  const auto a = sc.locations.find(first);
  const auto b = sc.locations.find(last);
  REQUIRE(a);
  REQUIRE(b);
  CHECK(a->file == "lattice.yaml");
  CHECK(a->line < b->line);
  // The lines are the file's: the last robot's target is on a line naming that robot's target.
  std::size_t at = 0;
  for (int line = 1; line < b->line; ++line) at = text.find('\n', at) + 1;
  CHECK(text.compare(at + static_cast<std::size_t>(b->column) - 1, 1, "[") == 0);
  CHECK(text.substr(at, text.find('\n', at) - at).find("target") != std::string::npos);
  CHECK_FALSE(sc.locations.has("robots." + sc.robots[k].name + ".mass"));
}
