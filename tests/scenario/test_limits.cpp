// Input limits and message fixes of the scenario reader and validate() (issue #10): each case is
// a regression test asserting the exit-2 message text, not just that something throws.
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "bfsim/scenario/limits.hpp"
#include "bfsim/scenario/scenario.hpp"
#include "support.hpp"

using namespace bfsim;
namespace fs = std::filesystem;

namespace {

using test::edit;
using test::kBase;

// The message parse_scenario() gives (empty when it accepts).
std::string message(const std::string& yaml, const std::vector<Override>& sets = {},
                    const std::string& source = "f.yaml") {
  try {
    (void)parse_scenario(yaml, source, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string load_message(const std::string& path) {
  try {
    (void)load_scenario(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// ---- 1. unbounded inputs ----------------------------------------------------------------------

TEST_CASE("regression: a scenario file over 64 MiB is refused before it is read", "[limits]") {
  test::TempDir dir;
  const fs::path p = dir.write("huge.yaml", kBase);
  fs::resize_file(p, limits::kMaxFileBytes + 1);  // sparse: cheap to make
  CHECK(load_message(p.string()) ==
        p.string() + ": the file is 67108865 bytes, more than the limit of 67108864 (64 MiB) for a "
                     "scenario file");
}

TEST_CASE("regression: a FIFO or a device is refused, never read endlessly", "[limits]") {
  test::TempDir dir;
  const fs::path fifo = dir.path() / "pipe.yaml";
  REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  const std::string refused = ": is not a regular file (a pipe, device or socket); give a scenario file";
  CHECK(load_message(fifo.string()) == fifo.string() + refused);
  CHECK(load_message("/dev/zero") == "/dev/zero" + refused);
  // And through the CLI: exit 2, no hang.
  const auto r = test::run_bfsim({"check", "/dev/zero"});
  CHECK(r.exit_code == 2);
  CHECK(r.err == "/dev/zero" + refused + "\n");
}

TEST_CASE("regression: a complete graph over the edge limit is refused before it is allocated", "[limits]") {
  // 20 000 robots (aliases of one: a small file) would be 2e8 edges.
  std::string y = edit(kBase, "  - {name: L1,", "  - &r {name: L1,");
  std::string more;
  for (int k = 0; k < 20000 - 3; ++k) more += "  - *r\n";
  CHECK(message(y + more) == "f.yaml:14:8: graph: complete with 20000 robots is 199990000 edges, more "
                             "than the limit of 5000000; list the edges instead");
  // Just over the limit: 3163 robots = 5 000 703 edges.
  more.clear();
  for (int k = 0; k < 3163 - 3; ++k) more += "  - *r\n";
  CHECK(message(y + more).find("complete with 3163 robots is 5000703 edges") != std::string::npos);
}

TEST_CASE("regression: a file with more YAML values than the reader can hold is refused before parsing", "[limits]") {
  // 10 MB of "0," is 5 000 001 values: ~2.5 GB in yaml-cpp, refused up front.
  std::string list;
  list.reserve(10'000'100);
  for (int k = 0; k < 5'000'000; ++k) list += "0,";
  CHECK(message(kBase + "description: [" + list + "0]\n") ==
        "f.yaml: the file could hold 5000064 YAML values (counted by separators), more than the "
        "limit of 5000000");
}

TEST_CASE("regression: a robots list over 1 000 000 entries is refused before it is walked", "[limits]") {
  std::string y = edit(kBase, "  - {name: L1,", "  - &r {name: L1,");
  std::string more;
  more.reserve(7 * 1000000);
  for (int k = 0; k < 1000000 - 2; ++k) more += "  - *r\n";
  CHECK(message(y + more) == "f.yaml:16:3: robots: 1000001 robots, more than the limit of 1000000");
}

TEST_CASE("regression: a --set key over 4096 characters or 64 segments is refused", "[limits]") {
  const std::string long_key(5000, 'x');
  const std::string m = message(kBase, {{long_key + "=1"}});
  CHECK(m.find(": --set: the key is 5000 characters long, more than the limit of 4096") != std::string::npos);
  CHECK(m.size() < 400);  // the argument itself is cut in the location
  std::string deep = "a";
  for (int k = 0; k < 64; ++k) deep += ".a";
  CHECK(message(kBase, {{deep + "=1"}}) ==
        "--set '" + deep + "=1':1:1: --set: the key has 65 dotted segments, more than "
        "the limit of 64");
}

// ---- 2. line endings ----------------------------------------------------------------------------

TEST_CASE("regression: CR-only line endings are not an empty file", "[limits]") {
  std::string mac = kBase, dos;
  for (char& c : mac) {
    if (c == '\n') c = '\r';
  }
  for (char c : kBase) dos += c == '\n' ? std::string("\r\n") : std::string(1, c);
  CHECK(message(mac) == "");
  CHECK(message(dos) == "");
  // Lines are still counted right.
  std::string bad = edit(kBase, "  T: 4", "  T: 0");
  for (char& c : bad) {
    if (c == '\n') c = '\r';
  }
  CHECK(message(bad) == "f.yaml:9:6: controller.T: must be > 0, got 0");
}

// ---- 3. huge echoed values --------------------------------------------------------------------

TEST_CASE("regression: a 1 MB value echoed in a message is cut to about 60 characters", "[limits]") {
  const std::string huge(1'000'000, 'x');
  const std::string m = message(edit(kBase, "name: t", "name: " + huge));
  CHECK(m == "f.yaml:1:7: name: used as a folder name: letters, digits, '_', '-' or '.' (at most 64), "
             "got '" + std::string(59, 'x') + "…' (1000000 bytes)");
  const std::string m2 = message(edit(kBase, "  a: 2", "  a: " + huge));
  CHECK(m2 == "f.yaml:6:6: controller.a: expected a number, got '" + std::string(59, 'x') +
                  "…' (1000000 bytes)");
  // A long unknown key is cut in the FIELD too (YAML itself refuses implicit keys over 1024).
  const std::string m3 = message(kBase + std::string(1000, 'k') + ": 1\n");
  CHECK(m3.rfind("f.yaml:19:1: " + std::string(60, 'k') + "… (1000 bytes): unknown field; allowed", 0) == 0);
  CHECK(message(kBase + huge + ": 1\n") == "f.yaml:19:1000001: not valid YAML: illegal map value");
}

// ---- 4. blame the --set argument ----------------------------------------------------------------

TEST_CASE("regression: a duplicate robot name made by --set is blamed on the --set argument", "[limits]") {
  CHECK(message(kBase, {{"robots.F1.name=L1"}}) ==
        "--set 'robots.F1.name=L1':1:16: robots[2].name: duplicate robot name 'L1'");
  CHECK(message(kBase, {{"robots.2.name=L 1"}}) ==
        "--set 'robots.2.name=L 1':1:15: robots[2].name: robot names use letters, digits, '_', '-' or "
        "'.' (at most 64), got 'L 1'");
}

// ---- 5. digits -------------------------------------------------------------------------------------

TEST_CASE("regression: a value just past a limit prints enough digits to show why it fails", "[limits]") {
  CHECK(message(edit(kBase, "[0.5, -3.5]", "[1000000.0000000005, -3.5]")) ==
        "f.yaml:18:40: robots.F1.start[0]: must be within +-1000000 (simulator limit), got "
        "1000000.0000000005");
  CHECK(message(edit(kBase, "[0.5, -3.5]", "[0.5, -1000000.0000000005]")) ==
        "f.yaml:18:45: robots.F1.start[1]: must be within +-1000000 (simulator limit), got "
        "-1000000.0000000005");
  CHECK(message(edit(kBase, "  h: 6", "  h: 1000.0000000001")) ==
        "f.yaml:8:6: controller.h: must be <= 1000 (simulator limit), got 1000.0000000001");
  // Ordinary values keep their short form.
  CHECK(message(edit(kBase, "  h: 6", "  h: 2000")) ==
        "f.yaml:8:6: controller.h: must be <= 1000 (simulator limit), got 2000");
}

// ---- 6. lower bounds -----------------------------------------------------------------------------

TEST_CASE("regression: a, b, h, max_force, mass and S refuse values below 1e-9", "[limits]") {
  CHECK(message(edit(kBase, "  a: 2", "  a: 1e-300")) == "f.yaml:6:6: controller.a: must be >= 1e-09, got 1e-300");
  CHECK(message(edit(kBase, "  b: 5", "  b: 1e-10")) == "f.yaml:7:6: controller.b: must be >= 1e-09, got 1e-10");
  CHECK(message(edit(kBase, "  h: 6", "  h: 1e-12")) == "f.yaml:8:6: controller.h: must be >= 1e-09, got 1e-12");
  CHECK(message(kBase + "physics: {max_force: 1e-300}\n") ==
        "f.yaml:19:22: physics.max_force: must be >= 1e-09, got 1e-300");
  CHECK(message(edit(kBase, "target: [0, -4]}", "target: [0, -4], mass: 1e-300}")) ==
        "f.yaml:18:75: robots.F1.mass: must be >= 1e-09, got 1e-300");
  CHECK(message(edit(kBase, "target: [0, -4]}", "target: [0, -4], S: [1, 1e-10]}")) ==
        "f.yaml:18:76: robots.F1.S[1]: diagonal entries must be within [1e-9, 1e9] (simulator limit), "
        "got 1e-10");
  CHECK(message(edit(kBase, "  a: 2", "  a: 1e-9")) == "");  // the bound itself is allowed
}

// ---- 7. a second document ------------------------------------------------------------------------

TEST_CASE("regression: a second YAML document is refused, not ignored", "[limits]") {
  CHECK(message(kBase + "---\nname: other\n") ==
        "f.yaml:20:1: a second YAML document ('---'): a scenario file holds one scenario");
  CHECK(message("---\n" + kBase) == "");  // an explicit start of the only document is fine
  CHECK(message(kBase + "...\n") == "");  // so is an explicit end
}

// ---- 8. coincident targets -----------------------------------------------------------------------

TEST_CASE("regression: targets closer than the bearing resolution are refused, whatever the radii", "[limits]") {
  // Robot radius at its minimum (1e-6): the spacing check already refuses targets 1e-12 apart.
  std::string y = edit(kBase, "target: [0, -4]}", "target: [0, -4], radius: 1e-6}");
  y = edit(y, "start: [4, 0]}", "start: [4, 0], radius: 1e-6}");
  y = edit(y, "start: [0, 0]}", "start: [0, 0], radius: 1e-6}");
  CHECK(message(edit(y, "target: [0, -4]", "target: [4, 1e-12]")) ==
        "f.yaml:18:60: robots.F1.target: target is 1e-12 m from robot 'L2', closer than 2*radius = "
        "2e-06 m (the bodies would overlap)");
  // collision.radius has no lower bound: far from the origin, 5e-7 m apart is more than 2*radius
  // (2e-7) but within 1e-12 of the coordinates (1e-6 m at 1e6): no bearing, so refused.
  std::string far = edit(kBase, "radius: 0.2", "radius: 1e-7");
  far = edit(far, "start: [4, 0]}", "start: [999999, 0]}");
  far = edit(far, "target: [0, -4]", "target: [999999.0000005, 0]");
  CHECK(message(far) ==
        "f.yaml:18:60: robots.F1.target: target is 5.000038072e-07 m from robot 'L2', so close the "
        "bearing between them is undefined (they coincide within 1e-12 of their coordinates' "
        "magnitude)");
  // Starts too.
  std::string starts = edit(kBase, "radius: 0.2", "radius: 1e-7");
  starts = edit(starts, "start: [4, 0]}", "start: [999999, 0]}");
  starts = edit(starts, "start: [0.5, -3.5]", "start: [999999.0000005, 0]");
  CHECK(message(starts).find("f.yaml:18:39: robots.F1.start: start is 5.000038072e-07 m") == 0);
  CHECK(message(starts).find("bearing between them is undefined") != std::string::npos);
}

// ---- 9. a path that is not UTF-8 ------------------------------------------------------------------

TEST_CASE("regression: a scenario path that is not valid UTF-8 is kept as given", "[limits]") {
  test::TempDir dir;
  const fs::path p = dir.path() / "bad\xff\xfe.yaml";
  { std::ofstream(p) << kBase; }
  const Scenario sc = load_scenario(p.string());
  CHECK(sc.source == p.string());
  CHECK(load_message((dir.path() / "nope\xff.yaml").string()).find("cannot read the file") != std::string::npos);
}

// ---- 10. physics steps -----------------------------------------------------------------------------

TEST_CASE("regression: more than 1e7 physics steps per tick or 1e10 in all is refused", "[limits]") {
  std::string y = edit(kBase, "  T: 4", "  T: 100");
  y = edit(y, "  tick: 0.01", "  tick: 100");
  y = edit(y, "duration: 5", "duration: 200");
  CHECK(message(y + "physics: {step: 1e-6, motor_tau: 1e-6}\n") ==
        "f.yaml:10:9: controller.tick: tick / physics.step = 100000000 physics steps per control tick, "
        "more than the limit of 1e7");
  CHECK(message(edit(kBase, "duration: 5", "duration: 2e4") + "physics: {step: 1e-6, motor_tau: 1e-6}\n") ==
        "f.yaml:3:11: duration: more than 1e10 physics steps (duration / physics.step); shorten it or "
        "lengthen the step");
}

// ---- hostile inputs found while attacking the reader ----------------------------------------------

TEST_CASE("regression: record.every far below zero is refused, not wrapped to a valid stride", "[limits][attack]") {
  // -4294967295 used to be cut to int as 1 and accepted.
  CHECK(message(kBase + "record: {every: -4294967295}\n") ==
        "f.yaml:19:17: record.every: must be >= 1 (a stride in control ticks)");
  const Scenario sc = parse_scenario(kBase + "record: {every: 99999999999}\n", "f.yaml");
  CHECK(sc.record_every == (1 << 30));
}

TEST_CASE("regression: every 64-bit seed is accepted, and only those", "[limits][attack]") {
  CHECK(parse_scenario(kBase + "seed: 18446744073709551615\n", "f.yaml").seed == 18446744073709551615ULL);
  CHECK(message(kBase + "seed: 18446744073709551616\n") ==
        "f.yaml:19:7: seed: expected an integer, got '18446744073709551616'");
  CHECK(message(kBase + "seed: -1\n") == "f.yaml:19:7: seed: must be >= 0, got -1");
}

TEST_CASE("regression: NaN and infinity in every spelling are refused", "[limits][attack]") {
  for (const char* nan : {".nan", ".NaN", ".NAN", ".inf", "-.Inf", "+.INF"}) {
    INFO(nan);
    CHECK(message(edit(kBase, "  T: 4", std::string("  T: ") + nan)) ==
          std::string("f.yaml:9:6: controller.T: must be a finite number, got '") + nan + "'");
  }
  for (const char* word : {"nan", "NaN", "inf", "infinity", "1e400"}) {
    INFO(word);
    const std::string m = message(edit(kBase, "  T: 4", std::string("  T: ") + word));
    CHECK(m.rfind("f.yaml:9:6: controller.T: ", 0) == 0);
    CHECK((m.find("finite") != std::string::npos || m.find("expected a number") != std::string::npos));
  }
}

TEST_CASE("regression: control characters and non-UTF-8 bytes in a value keep the message one printable line",
          "[limits][attack]") {
  CHECK(message(edit(kBase, "name: t", "name: \"a\\nb\\u0000c\"")) ==
        "f.yaml:1:7: name: used as a folder name: letters, digits, '_', '-' or '.' (at most 64), got "
        "'a\\nb\\x00c'");
  CHECK(message(edit(kBase, "law: finite_time", "law: \"fin\xff\xfe\"")) ==
        "f.yaml:5:8: controller.law: unknown law 'fin\\xFF\\xFE'; expected one of: finite_time, proportional, tracking");
  // A key with a NUL byte names the field printably.
  CHECK(message(kBase + "\"du\\0r\": 1\n") ==
        "f.yaml:19:1: du\\x00r: unknown field; allowed here: name, description, seed, dimension, "
        "duration, controller, collision, physics, record, metrics, graph, robots, expect, sensing, "
                    "disturbances, maneuver, obstacles, arena");
  // A --set value with a newline: the location stays on one line.
  const std::string m = message(kBase, {{"controller.T=\"a\nb\""}});
  CHECK(m.find('\n') == std::string::npos);
}

TEST_CASE("regression: anchors and aliases across robots are read like copies", "[limits][attack]") {
  const std::string y = edit(kBase, "  - {name: L1,", "  - &r {name: L1,") + "  - *r\n";
  // yaml-cpp aliases share the anchored node: the location is the anchor's.
  CHECK(message(y) == "f.yaml:16:15: robots[3].name: duplicate robot name 'L1'");
  // An alias to a mapping used as a whole section.
  CHECK(message(kBase + "physics: &p {step: 0.005}\nmetrics: *p\n").find("metrics.step: unknown field") !=
        std::string::npos);
}

TEST_CASE("regression: deeply nested flow collections are an error, not a stack overflow", "[limits][attack]") {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string m = message(edit(kBase, "  T: 4", "  T: " + deep));
  CHECK(m.rfind("f.yaml:9:", 0) == 0);
  CHECK(m.find("not valid YAML") != std::string::npos);
  const std::string maps = std::string(100000, '{') + std::string(100000, '}');
  CHECK(message("x: " + maps + "\n").find("not valid YAML") != std::string::npos);
  // Block maps nested 5000 deep: yaml-cpp's depth guard said "bad file".
  std::string block = kBase;
  for (int k = 0; k < 5000; ++k) block += std::string(2 * k, ' ') + "a:\n";
  CHECK(message(block).find(": not valid YAML: nested too deeply for the YAML reader") != std::string::npos);
}

TEST_CASE("regression: a NUL byte in the file: yaml-cpp quotes a line break, the message stays one line",
          "[limits][attack]") {
  const std::string m = message(kBase + std::string(1, '\0') + "\n");
  CHECK(m == "f.yaml:20:1: not valid YAML: unknown escape character: \\n");
}

TEST_CASE("regression: exotic whitespace and encodings are read or refused with a located line", "[limits][attack]") {
  CHECK(message("\xEF\xBB\xBF" + kBase) == "");  // a UTF-8 byte-order mark
  // Tabs for indentation are not YAML.
  CHECK(message(edit(kBase, "  T: 4", "\tT: 4")).rfind("f.yaml:", 0) == 0);
  // A no-break space after a number makes it text.
  CHECK(message(edit(kBase, "  T: 4", "  T: 4\xC2\xA0")) == "f.yaml:9:6: controller.T: expected a number, got '4\xC2\xA0'");
  CHECK(message(edit(kBase, "dimension: 2", "dimension: 4294967298")) ==
        "f.yaml:2:12: dimension: must be 2 or 3, got 4294967298");
}
