#include <catch2/catch.hpp>
#include "support.hpp"

#include <fcntl.h>
#include <csignal>
#include <cstdlib>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "bfsim/app/sweep.hpp"
#include "bfsim/core/error.hpp"
#include "bfsim/scenario/scenario.hpp"

namespace test {

namespace fs = std::filesystem;

namespace {
// exe + args as an execv() argument vector; the strings live in `storage`.
std::vector<char*> argv_of(const std::string& exe, const std::vector<std::string>& args,
                           std::vector<std::string>& storage) {
  storage = {exe};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  return argv;
}
}  // namespace

ProcessResult run_program(const std::string& exe, const std::vector<std::string>& args,
                          const std::vector<std::pair<std::string, std::string>>& env,
                          const std::string& cwd) {
  TempDir tmp;
  const std::string out_path = (tmp.path() / "out").string();
  const std::string err_path = (tmp.path() / "err").string();
  std::vector<std::string> storage;
  std::vector<char*> argv = argv_of(exe, args, storage);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    const int o = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = open("/dev/null", O_RDONLY);
    dup2(o, 1);
    dup2(e, 2);
    dup2(in, 0);
    for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
    if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(126);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ProcessResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_text(out_path);
  r.err = read_text(err_path);
  return r;
}

ProcessResult run_bfsim(const std::vector<std::string>& args) { return run_program(BFSIM_EXE, args); }

int spawn_bfsim(const std::vector<std::string>& args, const std::string& err, bool ignore_sigint) {
  std::vector<std::string> storage;
  std::vector<char*> argv = argv_of(BFSIM_EXE, args, storage);
  const pid_t pid = fork();
  if (pid == 0) {
    if (ignore_sigint) signal(SIGINT, SIG_IGN);
    const int devnull = open("/dev/null", O_RDWR);
    dup2(devnull, 0);
    dup2(devnull, 1);
    dup2(err.empty() ? devnull : open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), 2);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int wait_exit(int pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TempDir::TempDir() {
  std::random_device rd;
  for (int attempt = 0; attempt < 100; ++attempt) {
    fs::path p = fs::temp_directory_path() / ("bfsim-test-" + std::to_string(rd()));
    if (fs::create_directory(p)) {
      path_ = p;
      return;
    }
  }
  throw std::runtime_error("cannot create a temp dir");
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

fs::path TempDir::write(const std::string& name, const std::string& text) const {
  const fs::path p = path_ / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string source_path(const std::string& rel) { return std::string(BFSIM_SOURCE_DIR) + "/" + rel; }

const std::string kBase =
    "name: t\n"                                                              // 1
    "dimension: 2\n"                                                         // 2
    "duration: 5\n"                                                          // 3
    "controller:\n"                                                          // 4
    "  law: finite_time\n"                                                   // 5
    "  a: 2\n"                                                               // 6
    "  b: 5\n"                                                               // 7
    "  h: 6\n"                                                               // 8
    "  T: 4\n"                                                               // 9
    "  tick: 0.01\n"                                                         // 10
    "collision:\n"                                                           // 11
    "  gamma: 0.5\n"                                                         // 12
    "  radius: 0.2\n"                                                        // 13
    "graph: complete\n"                                                      // 14
    "robots:\n"                                                              // 15
    "  - {name: L1, role: leader, start: [0, 0]}\n"                          // 16
    "  - {name: L2, role: leader, start: [4, 0]}\n"                          // 17
    "  - {name: F1, role: follower, start: [0.5, -3.5], target: [0, -4]}\n"; // 18

const std::string kBumpScenario =
    "name: bump\ndimension: 2\nduration: 14\n"
    "controller: {law: finite_time, a: 1, b: 2, h: 3, T: 12, tick: 0.01}\n"
    "collision: {gamma: 0.3, radius: 0.2}\ngraph: complete\nrobots:\n"
    "  - {name: L1, role: leader, start: [0, 0]}\n"
    "  - {name: L2, role: leader, start: [3, -2]}\n"
    "  - {name: F, role: follower, start: [0.05, 2], target: [0, -2]}\n";

std::string error_of(const std::string& yaml, const std::string& source) {
  try {
    bfsim::parse_scenario(yaml, source);
  } catch (const bfsim::InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string edit(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  s.replace(at, from.size(), to);
  return s;
}

std::vector<std::vector<std::string>> sweep_results_without_wall(const fs::path& dir) {
  std::ifstream in(dir / "results.csv");
  std::vector<std::vector<std::string>> rows;
  std::size_t wall = 0;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f = bfsim::split_csv_line(line);
    if (rows.empty())
      wall = static_cast<std::size_t>(std::find(f.begin(), f.end(), "wall_seconds") - f.begin());
    REQUIRE(wall < f.size());
    f.erase(f.begin() + static_cast<long>(wall));
    rows.push_back(f);
  }
  return rows;
}

}  // namespace test
