// The recorder: an observer of the run that writes its output folder — trajectory (every
// record.every ticks, and the last), metrics and events in the formats of io/formats.hpp,
// scenario.yaml, and summary.json (io/summary.hpp).
// CSVs are written as NAME.partial and renamed when the run ends; summary.json is written to a
// temporary name and renamed, so no reader ever sees a torn file.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bfsim/sim/simulate.hpp"
#include "bfsim/io/files.hpp"

namespace bfsim {

class Recorder {
 public:
  // Creates `dir` if needed. Throws InputError if it cannot be created or written.
  Recorder(const Model& m, std::filesystem::path dir);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void on_tick(const Model& m, const State& s);
  // Closes the CSVs, renames them into place and writes summary.json.
  void finish(const Model& m, const Summary& s);

  const std::filesystem::path& dir() const { return dir_; }

 private:
  struct Csv {
    std::FILE* f = nullptr;
    std::filesystem::path final_path;
  };
  Csv open_csv(const std::string& name, const std::string& header);
  void close_all(bool keep);

  std::filesystem::path dir_;
  Csv traj_, metrics_, events_;
  std::string line_;         // reused buffer
  std::vector<double> row_;  // reused binary record
  bool binary_ = false;
  bool finished_ = false;
};

}  // namespace bfsim
