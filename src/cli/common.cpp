#include "common.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "bfsim/app/report.hpp"
#include "spawn_defaults.hpp"

extern char** environ;

namespace bfsim::cli {

std::atomic<bool> g_stop{false};

namespace {
std::atomic<int> g_signal{0};

std::atomic<int> g_scopes{0};

extern "C" void on_signal(int sig) {
  if (g_stop.exchange(true)) {  // the second signal: die of it
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_signal.store(sig);
}

void set_stop_handlers(bool on) {
  struct sigaction sa {};
  sa.sa_handler = on ? on_signal : SIG_DFL;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}
}  // namespace

void install_signal_handlers() {
  std::signal(SIGPIPE, SIG_IGN);  // `bfsim test | head`: stdout's EPIPE is harmless, the JUnit file still gets written
}

StopScope::StopScope() {
  if (g_scopes++ == 0) set_stop_handlers(true);
}

DefaultSignals::DefaultSignals() {
  set_stop_handlers(false);
  if (g_stop.load()) std::raise(g_signal.load() ? g_signal.load() : SIGINT);  // already asked to stop
}

DefaultSignals::~DefaultSignals() {
  if (g_scopes.load() > 0) set_stop_handlers(true);
}

StopScope::~StopScope() {
  // Back to the default action; a signal that came meanwhile was seen (g_stop) by the caller.
  if (--g_scopes == 0 && !g_stop.load()) set_stop_handlers(false);
}

int interrupted_exit_code() { return 128 + (g_signal.load() ? g_signal.load() : SIGINT); }

std::string fmt(double v, int prec) { return format_g(v, prec); }

std::string fmt_opt(const std::optional<double>& v, const char* unit) {
  return v ? fmt(*v) + unit : std::string("n/a");
}

std::vector<Override> to_overrides(const std::vector<std::string>& sets) {
  std::vector<Override> out;
  for (const auto& s : sets) out.push_back({s});
  return out;
}

int spawn_wait(const std::vector<std::string>& args) {
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& x : a) argv.push_back(x.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  // The child starts with default signal actions (bfsim ignores SIGPIPE; the child must not).
  posix_spawnattr_t attr;
  init_default_signals(attr);
  const int rc = posix_spawn(&pid, argv[0], nullptr, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::filesystem::path program_path() {
  std::error_code ec;
  return std::filesystem::read_symlink("/proc/self/exe", ec);
}

std::filesystem::path data_dir() {
  namespace fs = std::filesystem;
  if (const char* p = std::getenv("BFSIM_TOOLS_DIR")) return p;
  std::error_code ec;
  const fs::path bin = program_path().parent_path();
  // bin/bfsim, or libexec/bfsim/bfsim-render in an install
  for (const fs::path& cand : {bin / "share" / "bfsim", bin / ".." / "share" / "bfsim", bin / ".." / ".." / "share" / "bfsim"}) {
    if (fs::exists(cand / "plot.py", ec)) return cand.lexically_normal();
  }
  return (bin / ".." / "share" / "bfsim").lexically_normal();
}

void make_plots(const std::string& run_dir, const std::string& format) {
  if (plot_run_folder(run_dir, format) != 0) {
    throw std::runtime_error("plotting failed (plot.py refused the run folder bfsim wrote)");
  }
}

int plot_run_folder(const std::string& run_dir, const std::string& format) {
  const char* env = std::getenv("BFSIM_PYTHON");
  const std::string py = env ? env : "/usr/bin/python3";  // Debian's: it sees python3-matplotlib
  const std::string script = (data_dir() / "plot.py").string();
  if (access(py.c_str(), X_OK) != 0) {
    throw std::runtime_error(py + " not found: install the Debian packages python3 and python3-matplotlib");
  }
  const int rc = spawn_wait({py, script, run_dir, "--format", format});
  if (rc == 3) throw std::runtime_error("matplotlib is missing: install the Debian package python3-matplotlib");
  if (rc == kExitBadInput) return rc;  // plot.py's fail(): it has said what is wrong
  if (rc != 0) throw std::runtime_error("plotting failed (" + script + " exited " + std::to_string(rc) + ")");
  return 0;
}

std::function<void(double, double)> progress_printer(const std::string& name) {
  if (!isatty(STDERR_FILENO)) return {};
  return [name](double t, double duration) {
    std::fprintf(stderr, "\r  %s: t = %.1f / %.1f s (%3.0f%%)", name.c_str(), t, duration,
                 100.0 * t / duration);
    std::fflush(stderr);
  };
}

}  // namespace bfsim::cli
