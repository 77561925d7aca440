// The scenario reader's YAML tree (src/scenario/yaml_doc): libyaml's fast reading must give exactly
// the tree yaml-cpp (the reference reader) gives — type, text and mark of every node — for every
// input it accepts, and must hand everything else to yaml-cpp.
#include <catch2/catch.hpp>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bfsim/core/error.hpp"
#include "bfsim/scenario/scenario.hpp"
#include "scenario/yaml_doc.hpp"
#include "support.hpp"
#include "tree_difference.hpp"

using bfsim::yaml_doc::Node;
using bfsim::yaml_doc::Tree;
using bfsim::yaml_doc::Type;

namespace {

struct Verdict {
  bool fast = false;           // libyaml read it
  bool reference_ok = false;   // yaml-cpp read it (one document at most)
  std::string difference;      // when both did: where the trees differ ("" = identical)
};

Verdict compare(const std::string& text) {
  Verdict v;
  const std::optional<Tree> fast = bfsim::yaml_doc::read_fast(text);
  v.fast = fast.has_value();
  Tree reference;
  try {
    const std::vector<YAML::Node> docs = YAML::LoadAll(text);
    v.reference_ok = docs.size() <= 1;
    if (docs.size() == 1) reference = bfsim::yaml_doc::from_yaml_cpp(docs[0]);
  } catch (const YAML::Exception&) {
    v.reference_ok = false;
  }
  if (v.fast && v.reference_ok) v.difference = test::tree_difference(fast->root(), reference.root());
  return v;
}

std::vector<std::filesystem::path> repository_yaml() {
  std::vector<std::filesystem::path> out;
  for (const char* dir : {"scenarios", "sweeps", "examples", "tests/fuzz/corpus", "tests/fuzz/regressions"}) {
    const std::filesystem::path root = std::filesystem::path(BFSIM_SOURCE_DIR) / dir;
    if (!std::filesystem::exists(root)) continue;
    for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
      if (e.is_regular_file()) out.push_back(e.path());
    }
  }
  return out;
}

// Hand-made cases for the corners where two YAML readers can part: nulls written and implied,
// quoting, tags, anchors, block scalars, flow collections, multi-byte text before a node, keys
// that are not plain words.
const std::vector<std::string> kCorners = {
    "",
    "# only a comment\n",
    "---\n",
    "--- \n...\n",
    "a:\nb: 1\n",
    "a:\n  b:\n  c: 2\nd: [1, 2]\n",
    "a: ~\nb: null\nc: Null\nd: NULL\ne: \"null\"\nf: 'null'\ng: !!str null\nh: nul\n",
    "- \n- a\n-\n",
    "{a: , b: 1}\n",
    "{a, b: 2}\n",
    "[a, [b, c], {d: e}]\n",
    "x: &anchor {p: 1, q: [2, 3]}\ny: *anchor\n",
    "x: &s 5\ny: *s\n",
    "text: |\n  line one\n  line two\n\nfolded: >-\n  a\n  b\n\nkeep: |+\n  k\n\n",
    "q: \"tab\\there \\u00e9 \\x41\"\ns: 'it''s'\n",
    "description: \"\xc3\xa9\xc3\xa9\xc3\xa9\", next: [1, 2]\nafter: {k: \xe2\x82\xac, v: 3}\n",
    "{d: \"\xc3\xa9\", n: 1}\n",
    "multi: this is\n  a plain scalar\n  on three lines\nnext: 1\n",
    "? complex\n: value\n",
    "[1, 2]: seq key\n",
    "n: 1e3\nm: -0.5\no: .inf\np: 0x1F\nq: 010\nr: +5\n",
    "robots:\n- {name: F1, role: follower}\n- name: F2\n  role: leader\n",
    "a: 1 # comment\n# between\nb:   2   \n",
    "k: v\n...\n",
    "%YAML 1.2\n---\nk: v\n",
    "key with spaces: 1\n\"quoted key\": 2\n",
    "a: !custom tagged\nb: !!int 3\n",
    "a:\n\tb: 1\n",
    "a: b: c\n",
    "- a\nb: c\n",
    "a: [1, 2\n",
    "k: v\n---\nk: w\n",
    // Found by tests/fuzz/fuzz_yaml.cpp (saved in tests/fuzz/regressions/yaml_*):
    "!",                       // a tag and no value: null to yaml-cpp
    "!: 8 0\n5\n",             // a tag before ':' makes yaml-cpp start a second document
    "name# x\n s: a\ron\n",   // a lone CR: a line break to libyaml only
    "&a x  7]! \nF oN",         // an anchored plain scalar on two lines: two documents to yaml-cpp
};

}  // namespace

TEST_CASE("libyaml and yaml-cpp read every YAML file of the repository to the same tree") {
  const auto files = repository_yaml();
  REQUIRE(files.size() >= 20);
  int fast = 0;
  for (const auto& f : files) {
    const std::string text = test::read_text(f);
    const Verdict v = compare(text);
    INFO(f.string());
    CHECK(v.difference == "");
    if (v.fast) {
      ++fast;
      // Never accept what the reference refuses (but for the saved fuzzer finds: see below).
      if (f.string().find("/regressions/") == std::string::npos) CHECK(v.reference_ok);
    }
    // Every shipped scenario takes the fast way.
    if (f.string().find("/scenarios/") != std::string::npos && f.extension() == ".yaml") CHECK(v.fast);
  }
  CHECK(fast >= 20);
}

TEST_CASE("libyaml and yaml-cpp agree on the corners of YAML or libyaml defers") {
  int fast = 0;
  for (const std::string& text : kCorners) {
    const Verdict v = compare(text);
    INFO(text);
    CHECK(v.difference == "");
    if (v.fast) {
      ++fast;
      CHECK(v.reference_ok);
    }
  }
  CHECK(fast >= 15);  // most corners are read fast; a corner read slowly is still exact
}

TEST_CASE("every prefix of a shipped scenario reads the same or is deferred to yaml-cpp") {
  // Cut anywhere, a scenario is a stream of half-written nodes: values gone missing (nulls
  // whose marks come from the next token), unclosed flow lists, keys without a colon.
  for (const char* name : {"paper_square.yaml", "occlusion_30.yaml", "convoy.yaml"}) {
    const std::string text = test::read_text(std::filesystem::path(BFSIM_SOURCE_DIR) / "scenarios" / name);
    REQUIRE(text.size() > 200);
    int compared = 0;
    for (std::size_t cut = 0; cut <= text.size(); cut += 3) {
      const Verdict v = compare(text.substr(0, cut));
      INFO(name << " cut at " << cut);
      REQUIRE(v.difference == "");
      if (v.fast) REQUIRE(v.reference_ok);
      compared += v.fast && v.reference_ok;
    }
    CHECK(compared > 30);
  }
}

TEST_CASE("a decoded number is yaml-cpp's number") {
  const std::vector<std::string> texts = {
      "0", "-0", "1", "-1", "12", "007", "0x1F", "+5", "1.5", "-2.25", ".5", "5.", "1e3", "1E-3", "-1.5e+300",
      "1e400", "1e-400", "4.9406564584124654e-324", "0.1", "3.141592653589793", "2.718281828459045235360287",
      "1e", "e5", "--1", "1.2.3", " 1", "1 ", ".inf", "-.inf", ".nan", "inf", "nan", "1_000", "",
      "9223372036854775807", "9223372036854775808", "-9223372036854775808", "18446744073709551615",
      "18446744073709551616", "123456789012345678", "1234567890123456789"};
  for (const std::string& t : texts) {
    INFO("'" << t << "'");
    double d1 = -7, d2 = -7;
    const bool ok1 = bfsim::yaml_doc::decode(t, d1), ok2 = YAML::convert<double>::decode(YAML::Node(t), d2);
    CHECK(ok1 == ok2);
    if (ok1 && ok2 && !(std::isnan(d1) && std::isnan(d2))) CHECK(std::memcmp(&d1, &d2, sizeof d1) == 0);
    long l1 = -7, l2 = -7;
    CHECK(bfsim::yaml_doc::decode(t, l1) == YAML::convert<long>::decode(YAML::Node(t), l2));
    CHECK(l1 == l2);
    std::uint64_t u1 = 7, u2 = 7;
    CHECK(bfsim::yaml_doc::decode(t, u1) == YAML::convert<std::uint64_t>::decode(YAML::Node(t), u2));
    CHECK(u1 == u2);
  }
}

TEST_CASE("an override replaces a node with a copy of the value and adds fields without a mark") {
  std::optional<Tree> t = bfsim::yaml_doc::read_fast("a: {k: 1}\nb: [x]\n");
  REQUIRE(t);
  const Tree value = bfsim::yaml_doc::from_yaml_cpp(YAML::Load("[5, 6]"));
  t->assign(t->root()["a"].id(), value.root());
  CHECK(t->root()["a"].is_sequence());
  CHECK(t->root()["a"][1].str() == "6");
  CHECK(t->root()["a"][1].mark().column == 4);  // the mark inside the value's text
  CHECK(t->root()["b"][0].str() == "x");
  const int section = t->add_map();
  t->append_pair(t->root().id(), "c", section);
  CHECK(t->root().size() == 3);
  CHECK(t->root()["c"].is_map());
  CHECK(t->root()["c"].mark().is_null());
  CHECK(t->root().key(2).str() == "c");
}

TEST_CASE("libyaml reads a plain scalar with a question mark in a flow map that yaml-cpp refuses") {
  // Valid YAML 1.2 ("r?" is a plain scalar); yaml-cpp 0.7 stops with "unknown token". The reader
  // then judges the field like any other: here an unknown one.
  const std::optional<Tree> t = bfsim::yaml_doc::read_fast("{r?: 0}");
  REQUIRE(t);
  CHECK(t->root().key(0).str() == "r?");
  CHECK(t->root()["r?"].mark().column == 5);
  CHECK_THROWS_AS(YAML::Load("{r?: 0}"), YAML::Exception);
}

// Issue #23: yaml-cpp makes an alias the node of its anchor, so "&a [*a]" is a node that holds
// itself; copying it into a Tree recursed until the stack overflowed (a segfault in check, run,
// --set, sweep files and bfsim.loads, which all read through from_yaml_cpp or load_sweep).
TEST_CASE("regression: an alias inside its own anchor is a located error, not a stack overflow", "[yaml][alias]") {
  struct Case {
    const char* text;
    int line, column;  // 1-based, of the anchored node that holds itself
  };
  for (const Case& c : {Case{"&a [*a]\n", 1, 1}, Case{"&a {k: *a}\n", 1, 1},
                        Case{"name: x\nrobots: &r\n  - {name: F1, extra: [1, {deeper: *r}]}\n", 2, 9},
                        Case{"a: &x {b: &y [1, {c: *x}]}\n", 1, 4}, Case{"k: &a {*a : 1}\n", 1, 4}}) {
    INFO(c.text);
    try {
      (void)bfsim::yaml_doc::from_yaml_cpp(YAML::Load(c.text));
      FAIL("accepted a value that contains itself");
    } catch (const YAML::ParserException& e) {
      CHECK(e.msg == "a YAML alias inside this anchored value refers to it (a value that would contain itself)");
      CHECK(e.mark.line + 1 == c.line);
      CHECK(e.mark.column + 1 == c.column);
    }
    try {
      (void)bfsim::parse_scenario(c.text, "loop.yaml");
      FAIL("parse_scenario accepted a value that contains itself");
    } catch (const bfsim::InputError& e) {
      CHECK(std::string(e.what()) ==
            "loop.yaml:" + std::to_string(c.line) + ":" + std::to_string(c.column) +
                ": not valid YAML: a YAML alias inside this anchored value refers to it (a value that would "
                "contain itself)");
    }
  }
  // --set: the column inside the argument, as for its other YAML errors.
  try {
    (void)bfsim::load_scenario(test::source_path("scenarios/paper_square.yaml"), {{"controller.T=&a [*a]"}});
    FAIL("--set accepted a value that contains itself");
  } catch (const bfsim::InputError& e) {
    CHECK(std::string(e.what()).rfind("--set 'controller.T=&a [*a]':1:14: controller.T: value is not valid YAML: "
                                      "a YAML alias inside this anchored value refers to it",
                                      0) == 0);
  }
  // An alias used twice side by side, or a value's alias next to it, is no loop: read as before.
  const Tree ok = bfsim::yaml_doc::from_yaml_cpp(YAML::Load("a: &v [1, 2]\nb: [*v, *v]\n"));
  CHECK(ok.root()["b"][1][1].str() == "2");
}

TEST_CASE("regression: nested aliases (\"billion laughs\") stop at the value limit, in bounded time",
          "[yaml][alias]") {
  // Ten levels of ten aliases each: 10^10 values once expanded, a few hundred bytes of text.
  std::string text = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int k = 1; k <= 10; ++k) {
    const std::string prev = "*l" + std::to_string(k - 1);
    text += "l" + std::to_string(k) + ": &l" + std::to_string(k) + " [";
    for (int j = 0; j < 10; ++j) text += (j ? ", " : "") + prev;
    text += "]\n";
  }
  const auto t0 = std::chrono::steady_clock::now();
  try {
    (void)bfsim::parse_scenario(text, "laughs.yaml");
    FAIL("accepted 10^10 values");
  } catch (const bfsim::InputError& e) {
    CHECK(std::string(e.what()).find(": not valid YAML: its aliases expand to more than 16000000 YAML values") !=
          std::string::npos);
    CHECK(e.where().line >= 1);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // 16 million nodes visited, then the error: ~2 s in a Release build, more under the
  // sanitizers; unbounded, the copy would never end (or exhaust memory first).
  CHECK(seconds < 60);
  // Expansion past yaml-cpp's own depth guard (each alias adds its anchor's depth): an error too.
  std::string deep = "a0: &a0 [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]\n";
  for (int k = 1; k < 100; ++k) {
    const std::string open(50, '['), close(50, ']');
    deep += "a" + std::to_string(k) + ": &a" + std::to_string(k) + " " + open + "*a" + std::to_string(k - 1) + close + "\n";
  }
  CHECK_THROWS_WITH(bfsim::parse_scenario(deep, "deep.yaml"), Catch::Contains(": not valid YAML: its aliases nest values more than 2000 deep"));
}
