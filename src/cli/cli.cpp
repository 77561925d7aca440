// The command line: one file per command (check, run, test, render, generate, plot), each
// calling the library; this file parses and reports errors at the boundary.
#include "cli/cli.hpp"

#include <iostream>

#include "bfsim/spec/error.hpp"
#include "bfsim/version.hpp"
#include "common.hpp"

namespace bfsim::cli {

int main(int argc, char** argv) {
  CLI::App app{"bfsim: finite-time bearing-only formation simulator (Bullet physics, FCL clearance)"};
  app.require_subcommand(1);
  const std::string version = std::string("bfsim ") + kVersion;
  app.set_version_flag("--version", version);
  Action action;
  add_check(app, action);
  add_run(app, action);
  add_test(app, action);
  add_render(app, action);
  add_generate(app, action);
  add_plot(app, action);
  add_sweep(app, action);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::CallForVersion&) {
    std::cout << version << "\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << "bfsim: " << e.what() << " (see bfsim --help)\n";
    return kExitBadInput;
  }

  try {
    install_signal_handlers();
    return action ? action() : 0;
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "bfsim: internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace bfsim::cli
