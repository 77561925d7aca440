// Issue #23 "Reliability III", the sweep part: inputs changed under --resume, malformed files in
// a sweep folder, the run-count limit, the seed, --out ownership and its lock, keep: full's size,
// the Slurm scripts' quoting, and Ctrl-C. Each case runs the real build/bfsim.
#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "bfsim/app/sweep.hpp"
#include "support.hpp"

namespace fs = std::filesystem;

namespace {

const std::string paper = test::source_path("scenarios/paper_square.yaml");

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

void one_line(const test::ProcessResult& r) {
  INFO(r.err);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_FALSE(contains(r.err, "internal error"));
  CHECK_FALSE(contains(r.err, "terminate called"));
}

// A sweep of the paper scenario: two grid points x `replicates`, each run `duration` s.
std::string sweep_text(const std::string& scenario, int replicates, double duration) {
  return "sweep: rel\nscenario: " + scenario + "\nset: {duration: " + std::to_string(duration) +
         "}\ngrid:\n  controller.T: [1, 1.5]\nrandom:\n  replicates: " +
         std::to_string(replicates) + "\n  seed: 3\n  fields: {controller.a: {uniform: [1, 3]}}\n";
}

const auto results_without_wall = test::sweep_results_without_wall;

// A finished sweep of `replicates` per point (0.5 s runs) in dir/o: its file and folder.
std::pair<std::string, fs::path> finished_sweep(const test::TempDir& dir, int replicates) {
  const auto file = dir.write("s.yaml", sweep_text(paper, replicates, 0.5)).string();
  const fs::path out = dir.path() / "o";
  REQUIRE(test::run_bfsim({"sweep", file, "--out", out.string(), "--no-plots"}).exit_code == 0);
  return {file, out};
}

int row_files(const fs::path& out) {
  std::error_code ec;
  int n = 0;
  for (const auto& e : fs::directory_iterator(out / "rows", ec))
    n += e.path().extension() == ".csv" && e.path().filename().string()[0] != '.';
  return n;
}

// Waits up to `seconds` for pid; kills it (and returns -1) if it is still running.
int exit_within(int pid, double seconds) {
  for (int k = 0; k < seconds * 100; ++k) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid)
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, SIGKILL);
  test::wait_exit(pid);
  return -1;
}

void append(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::app) << text;
}

}  // namespace

TEST_CASE(
    "regression: sweep: --resume refuses a sweep file, scenario or mesh edited since the start",
    "[cli][sweep][reliability]") {
  test::TempDir dir;
  // A copy of the mixed team (meshes) beside its meshes, and of the paper scenario.
  fs::create_directories(dir.path() / "scenarios");
  fs::create_directories(dir.path() / "assets" / "meshes");
  for (const char* m : {"ground_robot.obj", "quadrotor.obj", "quadrotor_large.stl"}) {
    fs::copy_file(test::source_path(std::string("assets/meshes/") + m),
                  dir.path() / "assets" / "meshes" / m);
  }
  const fs::path mixed = dir.write("scenarios/mixed.yaml",
                                   test::read_text(test::source_path("scenarios/mixed_team.yaml")));
  const fs::path square = dir.write("scenarios/square.yaml", test::read_text(paper));
  const fs::path file =
      dir.write("s.yaml",
                "sweep: inputs\nscenario: [scenarios/square.yaml, scenarios/mixed.yaml]\n"
                "set: {duration: 0.2}\n");
  const fs::path out = dir.path() / "o";
  REQUIRE(
      test::run_bfsim({"sweep", file.string(), "--out", out.string(), "--no-plots"}).exit_code ==
      0);
  const std::string inputs = test::read_text(out / "inputs.csv");
  CHECK(contains(inputs, fs::canonical(dir.path() / "assets/meshes/quadrotor.obj").string()));
  CHECK(std::count(inputs.begin(), inputs.end(), '\n') == 1 + 1 + 2 + 3);  // header, 1 + 2 + 3

  const std::vector<std::string> resume = {"sweep",      file.string(), "--out",
                                           out.string(), "--no-plots",  "--resume"};
  struct Edit {
    fs::path file;
    std::string text;
  };
  for (const Edit& e : {Edit{square, "# edited after the sweep\n"},
                        Edit{dir.path() / "assets/meshes/quadrotor.obj", "# edited\n"},
                        Edit{file, "# a comment\n"}}) {
    const std::string before = test::read_text(e.file);
    append(e.file, e.text);
    const auto r = test::run_bfsim(resume);
    INFO(e.file << ": " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(contains(r.err, fs::absolute(e.file).lexically_normal().string() +
                              ": --resume: changed since the sweep in"));
    one_line(r);
    std::ofstream(e.file, std::ios::binary | std::ios::trunc) << before;
  }
  const auto r = test::run_bfsim(resume);
  CHECK(r.exit_code == 0);
  CHECK(contains(r.err, "2 of 2 runs already done"));
}

TEST_CASE("regression: sweep: a torn or edited row is run again on --resume, dropped by gather",
          "[cli][sweep][reliability]") {
  test::TempDir dir;
  const auto [file, out] = finished_sweep(dir, 2);
  const auto expected = results_without_wall(out);
  REQUIRE(expected.size() == 5u);
  // Torn: half of row 1. Edited: row 2's point is not a number (gather's stoi threw).
  const std::string row1 = test::read_text(out / "rows/1.csv");
  std::ofstream(out / "rows/1.csv", std::ios::trunc) << row1.substr(0, row1.size() / 2);
  std::string row2 = test::read_text(out / "rows/2.csv");
  row2.replace(row2.find(','), 3, ",x,");
  std::ofstream(out / "rows/2.csv", std::ios::trunc) << row2;

  auto g = test::run_bfsim({"sweep", "gather", out.string(), "--no-plots"});
  INFO(g.err);
  CHECK(g.exit_code == 0);
  CHECK(contains(g.out, "2 of 4 runs finished (0 failed, 2 missing)"));
  CHECK(contains(g.err, "rows/1.csv: torn (not one whole line)"));
  CHECK(contains(g.err, "rows/2.csv: does not match its run in manifest.csv"));
  CHECK_FALSE(contains(g.err, "internal error"));

  const auto r = test::run_bfsim({"sweep", file, "--out", out.string(), "--no-plots", "--resume"});
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(contains(r.err, "rows/1.csv: torn (not one whole line): run again"));
  CHECK(contains(r.err, "resuming: 2 of 4 runs already done"));
  CHECK(results_without_wall(out) == expected);
}

TEST_CASE(
    "regression: sweep: an edited sweep.json, columns.csv or manifest.csv is exit 2 naming it",
    "[cli][sweep][reliability]") {
  test::TempDir dir;
  const auto [file, out] = finished_sweep(dir, 1);
  const auto expected = results_without_wall(out);
  struct Case {
    std::string name, text, located;
  };
  const std::string columns = test::read_text(out / "columns.csv");
  const std::string manifest = test::read_text(out / "manifest.csv");
  const std::vector<Case> cases = {
      // Fewer columns than the axes: gather read header[3 + a] and f[-1] out of bounds.
      {"columns.csv", "run_id,point\n", "columns.csv:1:1: not the column list of a sweep"},
      {"columns.csv", "", "columns.csv:1:1: not the column list"},
      {"sweep.json", "{\"runs\": \"two\", \"axes\": 1}", "sweep.json: runs: expected an integer"},
      {"sweep.json", "[1, 2]", "sweep.json: expected a JSON object"},
      {"sweep.json", "{\"runs\": 2, \"axes\": 40}", "columns.csv:1:1: not the column list"},
      {"sweep.json", "{\"runs\": 9, \"axes\": 1}", "manifest.csv:3:1: 2 runs, sweep.json says 9"},
      {"sweep.json", "{\"runs", "sweep.json: not valid JSON"},
      {"manifest.csv", manifest.substr(0, manifest.size() - 3), "manifest.csv:3:1: the last line"},
  };
  for (const auto& c : cases) {
    const std::string before = test::read_text(out / c.name);
    std::ofstream(out / c.name, std::ios::trunc) << c.text;
    const auto r = test::run_bfsim({"sweep", "gather", out.string(), "--no-plots"});
    INFO(c.name << " = " << c.text << " -> " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(contains(r.err, c.located));
    one_line(r);
    std::ofstream(out / c.name, std::ios::trunc) << before;
  }
  // On --resume the derived files are rewritten from the sweep (said), and the results kept.
  std::ofstream(out / "columns.csv", std::ios::trunc) << "run_id,point\n";
  const auto r = test::run_bfsim({"sweep", file, "--out", out.string(), "--no-plots", "--resume"});
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(contains(r.err, "columns.csv: did not match the sweep; rewritten"));
  CHECK(test::read_text(out / "columns.csv") == columns);
  CHECK(results_without_wall(out) == expected);
}

TEST_CASE("regression: sweep: a FIFO or a link to /dev/zero neither hangs nor fills memory",
          "[cli][sweep][reliability]") {
  test::TempDir dir;
  const auto [file, out] = finished_sweep(dir, 1);
  fs::remove(out / "rows/0.csv");
  fs::remove(out / "rows/1.csv");
  REQUIRE(mkfifo((out / "rows/0.csv").c_str(), 0644) == 0);
  fs::create_symlink("/dev/zero", out / "rows/1.csv");
  const fs::path err = dir.path() / "err.txt";
  int pid = test::spawn_bfsim({"sweep", "gather", out.string(), "--no-plots"}, err);
  CHECK(exit_within(pid, 20) == 0);
  const std::string e = test::read_text(err);
  CHECK(contains(e, "rows/0.csv: is not a regular file"));
  CHECK(contains(e, "rows/1.csv: is a symbolic link"));
  CHECK(contains(test::read_text(out / "aggregate.md"), "0 of 2 runs finished"));
  // --resume could not replace them: refused before anything runs.
  pid = test::spawn_bfsim({"sweep", file, "--out", out.string(), "--no-plots", "--resume"}, err);
  CHECK(exit_within(pid, 20) == 2);
  CHECK(contains(test::read_text(err), "rows/0.csv: rows: exists and is a FIFO"));
  // The sweep file and its scenario: a FIFO and /dev/zero.
  const fs::path fifo = dir.path() / "fifo.yaml";
  REQUIRE(mkfifo(fifo.c_str(), 0644) == 0);
  pid = test::spawn_bfsim({"sweep", fifo.string(), "--out", (dir.path() / "o2").string()}, err);
  CHECK(exit_within(pid, 20) == 2);
  CHECK(contains(test::read_text(err), "fifo.yaml: is not a regular file"));
  const auto zero = dir.write("z.yaml", "sweep: z\nscenario: /dev/zero\n").string();
  pid = test::spawn_bfsim({"sweep", zero, "--out", (dir.path() / "o3").string()}, err);
  CHECK(exit_within(pid, 20) == 2);
  CHECK(contains(test::read_text(err), "z.yaml:2:11: scenario: cannot read '/dev/zero'"));
}

TEST_CASE("regression: sweep: 4 axes of 256 values are refused at grid, not wrapped to 0 runs",
          "[cli][sweep][reliability]") {
  test::TempDir dir;
  auto values = [](double from) {
    std::string v = "[";
    for (int k = 0; k < 256; ++k) v += (k ? ", " : "") + std::to_string(from + 0.01 * k);
    return v + "]";
  };
  const auto file =
      dir.write("big.yaml",
                "sweep: big\nscenario: " + paper + "\ngrid:\n  controller.T: " + values(1) +
                    "\n  controller.a: " + values(1) + "\n  controller.b: " + values(1) +
                    "\n  duration: " + values(2) + "\n")
          .string();
  auto r = test::run_bfsim({"sweep", file, "--out", (dir.path() / "o").string()});
  CHECK(r.exit_code == 2);
  CHECK(contains(r.err, "big.yaml:6:3: grid: the grid has more than 1000000 points"));
  one_line(r);
  CHECK_FALSE(fs::exists(dir.path() / "o"));
  // 1000 points x 1001 replicates.
  std::string thousand = "[";
  for (int k = 0; k < 1000; ++k) thousand += (k ? ", " : "") + std::to_string(1 + 0.001 * k);
  const auto file2 = dir.write("rep.yaml", "sweep: rep\nscenario: " + paper +
                                               "\ngrid:\n  controller.T: " + thousand +
                                               "]\nrandom: {replicates: 1001}\n")
                         .string();
  r = test::run_bfsim({"sweep", file2, "--out", (dir.path() / "o").string()});
  CHECK(r.exit_code == 2);
  CHECK(contains(r.err, "rep.yaml:5:22: random.replicates: 1000 grid points x 1001 replicates"));
  one_line(r);
}

TEST_CASE("regression: sweep: a seed in grid, set or random.fields is refused at its key",
          "[cli][sweep][reliability]") {
  test::TempDir dir;
  const std::string head = "sweep: s\nscenario: " + paper + "\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"grid:\n  seed: [1, 2]\n", "s.yaml:4:3: grid.seed: the runs' seeds derive from random.seed"},
      {"set: {seed: 4}\n", "s.yaml:3:7: set.seed: the runs' seeds derive from random.seed"},
      {"random: {fields: {seed: {uniform: [1, 9]}}}\n", "s.yaml:3:19: random.fields.seed:"}};
  for (const auto& [body, located] : cases) {
    const auto f = dir.write("s.yaml", head + body).string();
    const auto r = test::run_bfsim({"sweep", f, "--out", (dir.path() / "o").string()});
    INFO(body << " -> " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(contains(r.err, located));
    one_line(r);
  }
}

TEST_CASE(
    "regression: sweep: --out holding the user's results or a file is refused, one sweep at a time",
    "[cli][sweep][reliability]") {
  test::TempDir dir;
  const auto file = dir.write("s.yaml", sweep_text(paper, 1, 0.5)).string();
  // The user's own results.csv and aggregate.md are not replaced.
  const fs::path mine = dir.path() / "mine";
  fs::create_directories(mine);
  std::ofstream(mine / "results.csv") << "my results\n";
  std::ofstream(mine / "aggregate.md") << "# my notes\n";
  auto r = test::run_bfsim({"sweep", file, "--out", mine.string(), "--no-plots"});
  CHECK(r.exit_code == 2);
  CHECK(contains(
      r.err, mine.string() + ": --out: holds files a sweep writes (results.csv, aggregate.md)"));
  one_line(r);
  CHECK(test::read_text(mine / "results.csv") == "my results\n");
  CHECK_FALSE(fs::exists(mine / "manifest.csv"));
  // --out a regular file (was: internal error from create_directories).
  const fs::path afile = dir.write("afile", "x");
  r = test::run_bfsim({"sweep", file, "--out", afile.string(), "--no-plots"});
  CHECK(r.exit_code == 2);
  CHECK(contains(r.err, afile.string() + ": --out: exists and is not a folder"));
  one_line(r);
  CHECK(test::read_text(afile) == "x");
  // A second sweep into a folder a sweep is writing.
  const auto slow = dir.write("slow.yaml", sweep_text(paper, 3, 300)).string();
  const fs::path out = dir.path() / "o";
  const int pid = test::spawn_bfsim({"sweep", slow, "--out", out.string(), "--no-plots"},
                                    dir.path() / "err.txt", false);
  for (int k = 0; k < 3000 && !fs::exists(out / "manifest.csv"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  REQUIRE(fs::exists(out / "manifest.csv"));
  r = test::run_bfsim({"sweep", slow, "--out", out.string(), "--no-plots", "--resume"});
  CHECK(r.exit_code == 2);
  CHECK(contains(r.err, out.string() + ": --out: is being written by another bfsim process"));
  one_line(r);
  kill(pid, SIGINT);
  CHECK(exit_within(pid, 30) == 130);
  CHECK_FALSE(fs::exists(out / ".bfsim.lock"));
}

TEST_CASE(
    "regression: sweep: keep: full above 2 GiB is refused up front, a full disk ends with exit 1",
    "[cli][sweep][reliability]") {
  test::TempDir dir;
  const auto big = dir.write("big.yaml", sweep_text(paper, 2, 100000) + "keep: full\n").string();
  auto r = test::run_bfsim({"sweep", big, "--out", (dir.path() / "o").string(), "--no-plots"});
  CHECK(r.exit_code == 2);
  CHECK(contains(r.err, "big.yaml:10:7: keep: full would keep about"));
  CHECK(contains(r.err, "(4 runs; limit 2 GiB)"));
  one_line(r);
  CHECK_FALSE(fs::exists(dir.path() / "o"));

  // A disk that fills during the kept runs: exit 1 as it happens, not failed rows and exit 0.
  test::TempDir mnt;
  const fs::path disk = mnt.path() / "disk";
  fs::create_directory(disk);
  if (::mount("tmpfs", disk.c_str(), "tmpfs", 0, "size=256k") != 0) {
    WARN("skipped the full-disk half: cannot mount a tmpfs here (needs root, as in CI)");
    return;
  }
  const auto full = dir.write("full.yaml", sweep_text(paper, 2, 60) + "keep: full\n").string();
  r = test::run_bfsim({"sweep", full, "--out", (disk / "o").string(), "--no-plots"});
  ::umount2(disk.c_str(), MNT_DETACH);
  INFO(r.err);
  CHECK(r.exit_code == 1);
  CHECK(contains(r.err, "No space left on device"));
  one_line(r);
}

TEST_CASE(
    "regression: sweep: --slurm scripts hold no unquoted value: a newline or $(...) never runs",
    "[cli][sweep][reliability][slurm]") {
  test::TempDir dir;
  const auto file =
      dir.write("s.yaml", "sweep: sl\nscenario: " + paper + "\nset: {duration: 0.3}\n").string();
  // A newline in --out, --partition or --time: refused before anything is written.
  const fs::path nl = dir.path() / "a\n$(touch X)";
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--out", nl.string()},
        {"--out", (dir.path() / "o").string(), "--partition", "debug\n$(touch X)"},
        {"--out", (dir.path() / "o").string(), "--time", "1:00\ntouch X"},
        {"--out", (dir.path() / "o").string(), "--time", "1:00;touch X"}}) {
    std::vector<std::string> args = {"sweep", file, "--slurm", "--dry-run"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = test::run_program(BFSIM_EXE, args, {}, dir.path().string());
    INFO(r.err);
    CHECK(r.exit_code == 2);
    one_line(r);
  }
  CHECK_FALSE(fs::exists(nl));
  CHECK_FALSE(fs::exists(dir.path() / "o" / "slurm"));
  // $(...) without spaces is a valid folder name: written into the scripts, never run.
  const fs::path out = dir.path() / "sw$(touch${IFS}X)`touch${IFS}Y`";
  auto r = test::run_program(
      BFSIM_EXE,
      {"sweep", file, "--out", out.string(), "--slurm", "--dry-run", "--array-max", "1",
       "--no-plots", "--partition", "debug,long", "--time", "1-00:05"},
      {}, dir.path().string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  for (const char* script : {"array.sbatch", "gather.sbatch"}) {
    const auto n = test::run_program("/bin/bash", {"-n", (out / "slurm" / script).string()});
    CHECK(n.exit_code == 0);
  }
  const std::string array = test::read_text(out / "slurm" / "array.sbatch");
  CHECK(contains(array, "#SBATCH --partition=debug,long\n#SBATCH --time=1-00:05\n"));
  CHECK(contains(array, " --out '" + out.string() + "' --task"));
  // Run the scripts as Slurm would (task 0 of 1, then the gather): nothing in --out executes.
  r = test::run_program("/bin/bash", {(out / "slurm" / "array.sbatch").string()},
                        {{"SLURM_ARRAY_TASK_ID", "0"}}, dir.path().string());
  INFO(r.err);
  CHECK(r.exit_code == 0);
  r = test::run_program("/bin/bash", {(out / "slurm" / "gather.sbatch").string()}, {},
                        dir.path().string());
  CHECK(r.exit_code == 0);
  CHECK(contains(r.out, "1 of 1 runs finished (0 failed, 0 missing)"));
  CHECK_FALSE(fs::exists(dir.path() / "X"));
  CHECK_FALSE(fs::exists(dir.path() / "Y"));
  CHECK_FALSE(fs::exists(out / "slurm" / "X"));
}

TEST_CASE("regression: sweep: Ctrl-C stops it, gathers the done rows, and --resume completes it",
          "[cli][sweep][reliability][interrupt]") {
  test::TempDir dir;
  const auto file = dir.write("s.yaml", sweep_text(paper, 3, 600)).string();
  const fs::path ref = dir.path() / "ref";
  REQUIRE(test::run_bfsim({"sweep", file, "--out", ref.string(), "--no-plots", "--jobs", "2"})
              .exit_code == 0);
  const auto expected = results_without_wall(ref);
  REQUIRE(expected.size() == 7u);
  // In the foreground (SIGINT, SIGTERM) and in a script's background (SIGINT starts ignored).
  struct Case {
    int sig;
    bool background;
  };
  for (const Case c : {Case{SIGINT, false}, Case{SIGTERM, false}, Case{SIGINT, true}}) {
    INFO("signal " << c.sig << (c.background ? " (background)" : ""));
    const fs::path out = dir.path() / ("o" + std::to_string(c.sig) + (c.background ? "b" : ""));
    const fs::path err = dir.path() / "err.txt";
    const int pid =
        test::spawn_bfsim({"sweep", file, "--out", out.string(), "--no-plots"}, err, c.background);
    const auto t0 = std::chrono::steady_clock::now();
    while (row_files(out) < 1 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    REQUIRE(row_files(out) >= 1);
    kill(pid, c.sig);
    CHECK(exit_within(pid, 30) == 128 + c.sig);
    const int done = row_files(out);
    CHECK(done < 6);
    const std::string e = test::read_text(err);
    CHECK(contains(e, "bfsim sweep: interrupted after " + std::to_string(done) +
                          " of 6 runs; rerun with --resume\n"));
    const auto partial = results_without_wall(out);
    CHECK(static_cast<int>(partial.size()) == 1 + done);
    for (std::size_t k = 1; k < partial.size(); ++k) {
      const auto want = std::find_if(expected.begin(), expected.end(),
                                     [&](const auto& row) { return row[0] == partial[k][0]; });
      REQUIRE(want != expected.end());
      CHECK(*want == partial[k]);
    }
    CHECK_FALSE(fs::exists(out / ".bfsim.lock"));
    const auto r = test::run_bfsim(
        {"sweep", file, "--out", out.string(), "--no-plots", "--resume", "--jobs", "2"});
    CHECK(r.exit_code == 0);
    CHECK(results_without_wall(out) == expected);
  }
}
