// bfsim without the renderer: `render` is listed in --help and handed to bfsim-render by exec
// (render_delegate.hpp); its options are parsed and documented there (`bfsim render --help`).
#include "render_delegate.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "common.hpp"

namespace bfsim::cli {

namespace {

// $BFSIM_RENDER_EXE, else bfsim-render beside this program (build tree, or an install that put
// both in bin/), else PREFIX/libexec/bfsim/bfsim-render (the install layout).
std::vector<std::filesystem::path> render_program_candidates() {
  namespace fs = std::filesystem;
  if (const char* p = std::getenv("BFSIM_RENDER_EXE")) return {p};
  const fs::path bin = program_path().parent_path();
  return {bin / "bfsim-render", (bin / ".." / "libexec" / "bfsim" / "bfsim-render").lexically_normal()};
}

}  // namespace

std::optional<int> delegate_render(int argc, char** argv) {
  int k = 1;
  while (k < argc && argv[k][0] == '-') ++k;  // --help / --version come before the command
  if (k >= argc || std::strcmp(argv[k], "render") != 0) return std::nullopt;
  std::string tried;
  for (const auto& exe : render_program_candidates()) {
    if (access(exe.c_str(), X_OK) != 0) {
      tried += (tried.empty() ? "" : ", ") + exe.string();
      continue;
    }
    std::vector<char*> args(argv, argv + argc);
    args.push_back(nullptr);
    execv(exe.c_str(), args.data());
    std::cerr << "bfsim: cannot start the renderer " << exe.string() << ": " << std::strerror(errno) << "\n";
    return 1;
  }
  std::cerr << "bfsim: the renderer bfsim-render is not installed (looked for " << tried
            << "); in a build tree: cmake --build " << program_path().parent_path().string()
            << " --target bfsim-render\n";
  return 1;
}

void add_render(CLI::App& app, Action&) {
  // Listed for `bfsim --help` only: a `render` command line never reaches the parser here.
  app.add_subcommand("render", "Render run folders or scenarios to MP4 (or PNG frames)")->allow_extras();
}

}  // namespace bfsim::cli
