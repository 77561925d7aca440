// Test helpers: run the bfsim executable, make scratch folders and files.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace test {

struct ProcessResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs build/bfsim with the given arguments (no shell), capturing stdout and stderr.
ProcessResult run_bfsim(const std::vector<std::string>& args);
// `cwd`: the working folder of the program (empty: this process's).
ProcessResult run_program(const std::string& exe, const std::vector<std::string>& args,
                          const std::vector<std::pair<std::string, std::string>>& env = {},
                          const std::string& cwd = "");
// Starts build/bfsim in the background (stdout discarded; stderr too, or into the file `err`);
// returns its pid. With `ignore_sigint` SIGINT starts ignored, as bash leaves it for a job a
// script starts with &.
int spawn_bfsim(const std::vector<std::string>& args, const std::string& err = "",
                bool ignore_sigint = false);
// Waits for a pid; returns the exit code (128 + signal if killed).
int wait_exit(int pid);

// A fresh, empty folder under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path path_;
};

std::string read_text(const std::filesystem::path& p);
// A sweep folder's results.csv, split, without its wall_seconds column (the rest is
// deterministic).
std::vector<std::vector<std::string>> sweep_results_without_wall(const std::filesystem::path& dir);

// A valid 3-robot scenario whose line numbers (in the comments) the bad-input tests assert.
extern const std::string kBase;
// L1 sits on F's straight path to its target: F touches L1 at t = 0.45 s and goes round it.
extern const std::string kBumpScenario;
// parse_scenario(yaml, source)'s InputError as its one line, or "(accepted)".
std::string error_of(const std::string& yaml, const std::string& source = "s.yaml");
// `s` with the first `from` replaced by `to` (the test fails if `from` is absent).
std::string edit(std::string s, const std::string& from, const std::string& to);
std::string source_path(const std::string& rel);  // path inside the source tree

}  // namespace test
