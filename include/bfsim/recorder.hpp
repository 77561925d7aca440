// The recorder: writes what a run measured into its output folder.
//   trajectory.csv  t,robot,x,y,z,vx,vy,vz,ux,uy,uz   (every record.every ticks, and the last)
//   trajectory.bin  instead, with record.format: binary (see kTrajectoryMagic)
//   metrics.csv     t,error,min_separation,min_clearance  (every tick)
//   events.csv      t,kind,robot_a,robot_b,value
//   summary.json    see summary_json()
// CSVs are written as NAME.partial and renamed when the run ends; summary.json is written to a
// temporary name and renamed, so no reader ever sees a torn file.
#pragma once

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bfsim/simulation.hpp"

namespace bfsim {

nlohmann::json summary_json(const Model& m, const Summary& s);

// trajectory.bin: the 8 bytes "BFSIMTR1", uint32 robots, uint32 fields (= 9), then per record a
// float64 t followed by robots x (x, y, z, vx, vy, vz, ux, uy, uz) float64, little-endian, robots
// in scenario order. Fixed 8 bytes a value: no text formatting or parsing, so large teams record
// and load several times faster than with CSV (sizes are similar).
inline constexpr char kTrajectoryMagic[9] = "BFSIMTR1";

// Before a run writes into `dir`: refuses (InputError naming --out) a folder that holds a
// previous run's summary.json unless `force`, in which case that run's outputs are removed first
// so the folder never mixes two runs.
void prepare_output_dir(const std::filesystem::path& dir, bool force);

// Writes `text` to `path` atomically (temporary file in the same folder, then rename).
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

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
  Csv open_csv(const std::string& name, const char* header);
  void close_all(bool keep);

  std::filesystem::path dir_;
  Csv traj_, metrics_, events_;
  std::string line_;         // reused buffer
  std::vector<double> row_;  // reused binary record
  bool binary_ = false;
  bool finished_ = false;
};

}  // namespace bfsim
