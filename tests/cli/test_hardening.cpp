// Guarantees users rely on in unattended batches: determinism (and a golden hash), atomic and
// consistent outputs, refusal to overwrite, clean interruption, no NaN for any accepted input,
// and clear errors when an external tool is missing.
#include <signal.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "support.hpp"

namespace fs = std::filesystem;

namespace {

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

// summary.json without the wall-clock fields, which are the only ones allowed to differ.
nlohmann::json stable_summary(const fs::path& dir) {
  auto j = nlohmann::json::parse(test::read_text(dir / "summary.json"));
  j.erase("wall_seconds");
  j.erase("real_time_factor");
  return j;
}

void wait_for(const fs::path& p) {
  for (int k = 0; k < 3000 && !fs::exists(p); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

bool has_non_finite_text(const std::string& csv) {
  for (const char* bad : {"nan", "inf", "NaN", "Inf"}) {
    if (csv.find(bad) != std::string::npos) return true;
  }
  return false;
}

const std::string paper = test::source_path("scenarios/paper_square.yaml");

}  // namespace

TEST_CASE("golden: the paper scenario's trajectory.csv hash is pinned", "[determinism]") {
  // Changes with: the compiler or its floating-point flags (-ffp-contract, -march=..., -ffast-math),
  // Bullet/FCL/Eigen versions, or any change to the physics, motors, law or recorder formatting.
  // If you changed one of those on purpose, update the value and say so in the CHANGELOG.
  test::TempDir dir;
  REQUIRE(test::run_bfsim({"run", paper, "-q", "--out", (dir.path() / "g").string()}).exit_code == 0);
  const std::string traj = test::read_text(dir.path() / "g" / "trajectory.csv");
  CHECK(traj.size() == 2074171u);
  CHECK(fnv1a(traj) == 0x1c0fc8c25803092eULL);
}

TEST_CASE("reruns give byte-identical outputs, wall-clock fields aside", "[determinism]") {
  test::TempDir dir;
  for (const char* name : {"a", "b"}) {
    REQUIRE(test::run_bfsim({"run", test::source_path("scenarios/lattice_12.yaml"), "-q", "--out",
                             (dir.path() / name).string()})
                .exit_code == 0);
  }
  for (const char* f : {"trajectory.csv", "metrics.csv", "events.csv", "scenario.yaml"}) {
    INFO(f);
    CHECK(test::read_text(dir.path() / "a" / f) == test::read_text(dir.path() / "b" / f));
  }
  CHECK(stable_summary(dir.path() / "a") == stable_summary(dir.path() / "b"));
}

TEST_CASE("run --threads 2 writes byte-identical run folders to --threads 1", "[determinism][threads]") {
  // Bullet's steps on a second thread beside the monitor and the recorder: CSV and binary
  // trajectories, sensing with noise, wind with white noise, and a generated team large enough
  // that the default (--threads 0) takes two threads itself.
  test::TempDir dir;
  const fs::path lattice = dir.path() / "lattice.yaml";
  REQUIRE(test::run_bfsim({"generate", "--robots", "600", "--out", lattice.string()}).exit_code == 0);
  struct Case {
    std::string scenario;
    std::vector<std::string> sets;
    std::string threads;  // against --threads 1
  };
  const std::vector<Case> cases = {
      {test::source_path("scenarios/paper_camera.yaml"), {"duration=4"}, "2"},
      {test::source_path("scenarios/wind.yaml"), {"duration=4", "record.format=binary"}, "2"},
      {lattice.string(), {"duration=0.3", "record.every=1"}, "0"},
  };
  int n = 0;
  for (const Case& c : cases) {
    INFO(c.scenario);
    std::vector<fs::path> outs;
    for (const std::string& threads : {std::string("1"), c.threads}) {
      outs.push_back(dir.path() / ("r" + std::to_string(n++)));
      std::vector<std::string> args = {"run", c.scenario, "-q", "--threads", threads, "--out", outs.back().string()};
      for (const std::string& set : c.sets) args.insert(args.end(), {"--set", set});
      REQUIRE(test::run_bfsim(args).exit_code == 0);
    }
    int files = 0;
    for (const auto& e : fs::directory_iterator(outs[0])) {
      if (e.path().filename() == "summary.json") continue;
      INFO(e.path().filename());
      CHECK(test::read_text(e.path()) == test::read_text(outs[1] / e.path().filename()));
      ++files;
    }
    CHECK(files >= 4);  // trajectory, metrics, events, scenario.yaml (+ sensing.csv)
    CHECK(stable_summary(outs[0]) == stable_summary(outs[1]));
  }
}

TEST_CASE("bfsim test --jobs 1 and --jobs 2 write identical runs", "[determinism]") {
  test::TempDir dir;
  const std::string scen = test::source_path("scenarios");
  REQUIRE(test::run_bfsim({"test", scen, "--jobs", "1", "--out", (dir.path() / "j1").string()}).exit_code == 0);
  REQUIRE(test::run_bfsim({"test", scen, "--jobs", "2", "--out", (dir.path() / "j2").string()}).exit_code == 0);
  int compared = 0;
  for (const auto& e : fs::directory_iterator(dir.path() / "j1")) {
    const fs::path other = dir.path() / "j2" / e.path().filename();
    INFO(e.path().filename());
    CHECK(test::read_text(e.path() / "trajectory.csv") == test::read_text(other / "trajectory.csv"));
    CHECK(test::read_text(e.path() / "metrics.csv") == test::read_text(other / "metrics.csv"));
    CHECK(stable_summary(e.path()) == stable_summary(other));
    ++compared;
  }
  // Every shipped scenario with an expect: block (16 files, 15 of them with one).
  int with_expect = 0;
  for (const auto& e : fs::directory_iterator(scen)) {
    if (e.path().extension() == ".yaml" && test::read_text(e.path()).find("\nexpect:") != std::string::npos) ++with_expect;
  }
  CHECK(with_expect == 15);
  CHECK(compared == with_expect);
  // Sensed runs' own files too (seeded noise: identical across --jobs).
  CHECK(test::read_text(dir.path() / "j1" / "paper_camera" / "sensing.csv") ==
        test::read_text(dir.path() / "j2" / "paper_camera" / "sensing.csv"));
  CHECK(test::read_text(dir.path() / "j1" / "scale_rotate" / "targets.csv") ==
        test::read_text(dir.path() / "j2" / "scale_rotate" / "targets.csv"));
}

TEST_CASE("a previous run is not overwritten without --force, and --force leaves no stale file",
          "[cli][force]") {
  test::TempDir dir;
  const std::string out = (dir.path() / "r").string();
  REQUIRE(test::run_bfsim({"run", paper, "-q", "--set", "duration=1", "--set", "record.format=binary", "--out", out})
              .exit_code == 0);
  auto r = test::run_bfsim({"run", paper, "-q", "--set", "duration=1", "--out", out});
  CHECK(r.exit_code == 2);
  CHECK(r.err == out + ": --out: holds a previous run (summary.json); pass --force to overwrite it\n");
  CHECK(fs::exists(fs::path(out) / "trajectory.bin"));  // untouched
  r = test::run_bfsim({"run", paper, "-q", "--set", "duration=1", "--out", out, "--force"});
  CHECK(r.exit_code == 0);
  CHECK(fs::exists(fs::path(out) / "trajectory.csv"));
  CHECK_FALSE(fs::exists(fs::path(out) / "trajectory.bin"));  // the old run's file is gone
}

TEST_CASE("SIGINT during render stops cleanly: a playable shorter video, no partial files",
          "[interrupt][video]") {
  test::TempDir dir;
  const fs::path run = dir.path() / "run";
  REQUIRE(test::run_bfsim({"run", paper, "-q", "--out", run.string()}).exit_code == 0);
  // 60 s at 0.02 s per video second: 90 001 frames, far more than the test waits for.
  const int pid = test::spawn_bfsim({"render", run.string(), "--speed", "0.02", "--width", "320", "--height", "180"});
  wait_for(run / "video.mp4.partial");
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  kill(pid, SIGINT);
  CHECK(test::wait_exit(pid) == 130);
  CHECK(fs::exists(run / "video.mp4"));
  CHECK_FALSE(fs::exists(run / "video.mp4.partial"));
  const auto probe = test::run_program("/usr/bin/ffprobe", {"-v", "error", "-show_entries", "stream=codec_name",
                                                            "-of", "csv=p=0", (run / "video.mp4").string()});
  CHECK(probe.out == "h264\n");
}

TEST_CASE("SIGTERM during a test batch stops it with exit 143 and an interrupted summary", "[interrupt]") {
  test::TempDir dir;
  const fs::path out = dir.path() / "out";
  const int pid = test::spawn_bfsim(
      {"test", paper, "--set", "duration=1e6", "--set", "controller.T=5e5", "--force-size", "--out", out.string()});
  // Signal only once the run is under way (its handler is installed by then).
  wait_for(out / "paper_square" / "metrics.csv.partial");
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  kill(pid, SIGTERM);
  CHECK(test::wait_exit(pid) == 143);
  const auto j = nlohmann::json::parse(test::read_text(out / "paper_square" / "summary.json"));
  CHECK(j["status"] == "interrupted");
  CHECK_FALSE(fs::exists(out / "paper_square" / "metrics.csv.partial"));
}

TEST_CASE("missing external tools are named with the package to install", "[cli][tools]") {
  test::TempDir dir;
  const fs::path run = dir.path() / "run";
  REQUIRE(test::run_bfsim({"run", paper, "-q", "--set", "duration=1", "--out", run.string()}).exit_code == 0);
  auto r = test::run_program(BFSIM_EXE, {"render", run.string(), "--width", "64", "--height", "64"},
                             {{"BFSIM_FFMPEG", "/nonexistent/ffmpeg"}});
  CHECK(r.exit_code == 1);
  CHECK(r.out.find("install the Debian package ffmpeg") != std::string::npos);
  CHECK_FALSE(fs::exists(run / "video.mp4.partial"));
  r = test::run_program(BFSIM_EXE, {"plot", run.string()}, {{"BFSIM_PYTHON", "/nonexistent/python3"}});
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("python3-matplotlib") != std::string::npos);
}

TEST_CASE("regression: extreme but valid scenarios never write NaN or infinity", "[numerics]") {
  test::TempDir dir;
  struct Extreme {
    const char* what;
    std::vector<std::string> sets;
  };
  const std::vector<Extreme> cases = {
      {"t >> T, tick landing exactly on T", {"controller.T=2", "duration=40"}},
      {"tick equal to T", {"controller.T=0.5", "controller.tick=0.5", "duration=5"}},
      {"extreme S, correct model", {"robots.F1.S=[1e-6, 1e6]", "robots.F2.S=[1e6, 1e-6]", "duration=55"}},
      {"extreme gains", {"controller.a=1e6", "controller.b=1e6", "controller.h=50", "duration=55"}},
      {"tiny T", {"controller.T=0.01", "controller.tick=0.005", "physics.step=0.005", "duration=1"}},
      {"weak motors", {"physics.max_force=0.01", "duration=55"}},
  };
  int n = 0;
  for (const Extreme& c : cases) {
    INFO(c.what);
    const std::string out = (dir.path() / std::to_string(n++)).string();
    std::vector<std::string> args{"run", paper, "-q", "--out", out};
    for (const auto& s : c.sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    const auto r = test::run_bfsim(args);
    CHECK(r.exit_code == 0);
    for (const char* f : {"trajectory.csv", "metrics.csv", "events.csv"}) {
      CHECK_FALSE(has_non_finite_text(test::read_text(fs::path(out) / f)));
    }
    const auto j = nlohmann::json::parse(test::read_text(fs::path(out) / "summary.json"));
    for (const char* key : {"error_final", "min_separation", "min_clearance", "max_control_norm", "max_control_rate"}) {
      INFO(key);
      CHECK(j[key].is_number());
    }
  }
}

TEST_CASE("more bad input: limits, formats and command lines are exit 2 with a clear line", "[cli][scenario]") {
  struct Bad {
    std::vector<std::string> args;
    const char* needle;
  };
  const std::vector<Bad> cases = {
      {{"check", paper, "--set", "robots.F1.start=[1e7, 0]"}, "robots.F1.start[0]: must be within +-1000000"},
      {{"check", paper, "--set", "robots.F1.S=[1e12, 1]"}, "robots.F1.S[0]: diagonal entries must be within [1e-9, 1e9]"},
      {{"check", paper, "--set", "controller.tick=1e-7", "--set", "physics.step=1e-7"}, "controller.tick: must be >= 1e-06"},
      {{"check", paper, "--set", "controller.h=1e4"}, "controller.h: must be <= 1000"},
      {{"check", paper, "--set", "duration=1e8"}, "duration: more than 1e9 control ticks"},
      {{"check", paper, "--set", "record.format=hdf5"}, "record.format: expected csv or binary"},
      {{"check", paper, "--set", "collision.radius=5000"}, "collision.radius: must be <= 1000"},
      {{"test", paper, "--jobs", "0"}, "--jobs"},
      {{"render", paper, "--width", "5"}, "--width"},
      {{"run", paper, "--bogus"}, "--bogus"},
      {{"plot", "/nonexistent/run"}, "not a bfsim run folder"},
      {{"test", "/nonexistent/dir"}, "cannot read the file"},
  };
  for (const Bad& c : cases) {
    const auto r = test::run_bfsim(c.args);
    INFO(c.args[0] << " " << c.args.back() << " -> " << r.out << r.err);
    CHECK(r.exit_code == 2);
    CHECK((r.err + r.out).find(c.needle) != std::string::npos);
    CHECK(r.err.find("terminate called") == std::string::npos);
  }
}
