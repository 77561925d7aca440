// What every bfsim command shares: exit codes, signals, number formatting, overrides, external
// programs, where bfsim's data files are.
#pragma once

#include <CLI/CLI.hpp>

#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bfsim/spec/scenario.hpp"

namespace bfsim::cli {

constexpr int kExitBadInput = 2;

// Set by SIGINT/SIGTERM; long loops stop at the next tick or frame with consistent outputs.
extern std::atomic<bool> g_stop;
void install_signal_handlers();
int interrupted_exit_code();  // 130 (SIGINT) or 143 (SIGTERM)

std::string fmt(double v, int prec = 4);
std::string fmt_opt(const std::optional<double>& v, const char* unit = "");

std::vector<Override> to_overrides(const std::vector<std::string>& sets);

// Runs a program with an argument vector (no shell); returns its exit code, -1 if it cannot start.
int spawn_wait(const std::vector<std::string>& args);

// Where plot.py and the matplotlib style are: $BFSIM_TOOLS_DIR, else share/bfsim beside the
// program (build tree: build/share/bfsim; install: PREFIX/share/bfsim).
std::filesystem::path data_dir();

// PNG plots of a run folder, by plot.py on Debian's python3 + matplotlib.
void make_plots(const std::string& run_dir);

// Progress on a terminal only: one line, rewritten in place.
std::function<void(double, double)> progress_printer(const std::string& name);

// A command adds its subcommand to `app` and sets `action` to run when it was chosen.
using Action = std::function<int()>;
void add_check(CLI::App& app, Action& action);
void add_run(CLI::App& app, Action& action);
void add_test(CLI::App& app, Action& action);
void add_render(CLI::App& app, Action& action);
void add_generate(CLI::App& app, Action& action);
void add_plot(CLI::App& app, Action& action);
void add_sweep(CLI::App& app, Action& action);

}  // namespace bfsim::cli
