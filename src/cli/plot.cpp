// bfsim plot RUN_DIR [--format png|svg|pdf]: the figures of a run folder (tools/plot.py), and
// plots.json, the record of what they drew.
#include <iostream>

#include "bfsim/io/files.hpp"
#include "bfsim/io/run_files.hpp"
#include "bfsim/io/run_folder.hpp"
#include "common.hpp"

namespace bfsim::cli {

namespace {
struct PlotArgs {
  std::string dir;
  std::string format = "png";
};
}  // namespace

void add_plot(CLI::App& app, Action& action) {
  auto a = std::make_shared<PlotArgs>();
  CLI::App* pl = app.add_subcommand("plot", "Plots of a run folder (Fig. 1-3 of the paper and more)");
  pl->add_option("run_dir", a->dir, "Run folder")->required();
  pl->add_option("--format", a->format, "png (default), svg or pdf")
      ->check(CLI::IsMember({"png", "svg", "pdf"}));
  pl->callback([a, &action] {
    action = [a] {
      check_run_folder_files(a->dir);  // symbolic links in a run folder are not followed
      (void)load_run(a->dir);  // a clear error for a folder that is not a run
      for (const RunFileEntry& e : kRunFiles) {  // what plot.py writes
        if (e.writer != RunFileWriter::plot) continue;
        const bool figure = e.file != RunFile::plots_json;
        check_output_file(std::filesystem::path(a->dir) / (std::string(e.name) + (figure ? "." + a->format : "")));
      }
      FolderLock lock(a->dir, "run_dir");
      if (plot_run_folder(a->dir, a->format) == kExitBadInput) return kExitBadInput;  // plot.py's line said why
      std::cout << "plots written to " << a->dir << "/fig{1_trajectories,2_controls,3_error,4_separation}." << a->format
                << " (what they show: plots.json)\n";
      return 0;
    };
  });
}

}  // namespace bfsim::cli
