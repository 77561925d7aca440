#include "bfsim/io/files.hpp"

#include <fstream>
#include <system_error>

#include "bfsim/spec/error.hpp"

namespace bfsim {

namespace fs = std::filesystem;

void prepare_output_dir(const fs::path& dir, bool force) {
  std::error_code ec;
  if (!fs::exists(dir / "summary.json", ec)) return;
  if (!force) {
    throw InputError({dir.string(), 0, 0}, "--out",
                     "holds a previous run (summary.json); pass --force to overwrite it");
  }
  for (const char* f : {"trajectory.csv", "trajectory.bin", "metrics.csv", "events.csv", "summary.json",
                        "scenario.yaml", "video.mp4", "fig1_trajectories.png", "fig2_controls.png",
                        "fig3_error.png", "fig4_separation.png"}) {
    fs::remove(dir / f, ec);
  }
  fs::remove_all(dir / "frames", ec);
}

void write_file_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError({path.string(), 0, 0}, "", "cannot write the file");
    }
  }
  fs::rename(tmp, path);
}

}  // namespace bfsim
