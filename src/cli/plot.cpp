// bfsim plot RUN_DIR: the PNG figures of a run folder.
#include <iostream>

#include "bfsim/io/files.hpp"
#include "bfsim/io/run_folder.hpp"
#include "common.hpp"

namespace bfsim::cli {

void add_plot(CLI::App& app, Action& action) {
  auto dir = std::make_shared<std::string>();
  CLI::App* pl = app.add_subcommand("plot", "PNG plots of a run folder (Fig. 1-3 of the paper and more)");
  pl->add_option("run_dir", *dir, "Run folder")->required();
  pl->callback([dir, &action] {
    action = [dir] {
      check_run_folder_files(*dir);  // symbolic links in a run folder are not followed
      (void)load_run(*dir);  // a clear error for a folder that is not a run
      for (const char* f : {"fig1_trajectories.png", "fig2_controls.png", "fig3_error.png", "fig4_separation.png"}) {
        check_output_file(std::filesystem::path(*dir) / f);
      }
      FolderLock lock(*dir, "run_dir");
      make_plots(*dir);
      std::cout << "plots written to " << *dir << "/fig{1_trajectories,2_controls,3_error,4_separation}.png\n";
      return 0;
    };
  });
}

}  // namespace bfsim::cli
