// The run folder's file formats, each a writer and a reader in one place (src/io/formats.cpp):
//   trajectory.csv  t,robot,x,y,z,vx,vy,vz,ux,uy,uz   one row per robot per recorded tick
//   trajectory.bin  "BFSIMTR1", uint32 robots, uint32 fields (= 9), then per record float64 t
//                   and robots x (x, y, z, vx, vy, vz, ux, uy, uz) float64, little-endian
//   metrics.csv     t,error,min_separation,min_clearance   every tick
//   events.csv      t,kind,robot_a,robot_b,value
//   sensing.csv     t,robot,neighbour,visible,reason   (runs with a sensing block: every edge at
//                   t = 0, then each change; metrics.csv then also has bearing_error,
//                   visible_edges, lambda_min_sensed)
//   targets.csv     t,robot,x,y,z   (runs with moving leaders: p*(t) of every robot per recorded tick)
// Numbers are written as the shortest text that reads back to the same double.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "bfsim/scenario/scenario.hpp"

namespace bfsim {

inline constexpr char kTrajectoryMagic[9] = "BFSIMTR1";
inline constexpr int kTrajectoryFields = 9;
inline constexpr const char* kTrajectoryHeader = "t,robot,x,y,z,vx,vy,vz,ux,uy,uz";
inline constexpr const char* kMetricsHeader = "t,error,min_separation,min_clearance";
inline constexpr const char* kEventsHeader = "t,kind,robot_a,robot_b,value";
// Runs with a sensing block: metrics.csv gains three columns, and sensing.csv logs visibility.
inline constexpr const char* kMetricsSensingHeader =
    "t,error,min_separation,min_clearance,bearing_error,visible_edges,lambda_min_sensed";
// Runs with obstacles or an arena: metrics.csv gains this last column (either layout above).
inline constexpr const char* kMetricsObstacleColumn = "min_obstacle_clearance";
inline constexpr const char* kSensingHeader = "t,robot,neighbour,visible,reason";
// Runs with moving leaders: targets.csv holds p*(t) of every robot at every recorded tick.
inline constexpr const char* kTargetsHeader = "t,robot,x,y,z";

// ---- writers: append to a buffer ----
void put_number(std::string& out, double v);  // shortest round-trip text; -0 and non-finite as 0
// One CSV row per robot at time t.
void append_trajectory_csv(std::string& out, double t, const Scenario& sc, const std::vector<Vec3>& p_W,
                           const std::vector<Vec3>& v_W, const std::vector<Vec3>& u);
// One binary record (t, then 9 values per robot).
void append_trajectory_bin(std::vector<double>& out, double t, const std::vector<Vec3>& p_W,
                           const std::vector<Vec3>& v_W, const std::vector<Vec3>& u);
std::string trajectory_bin_header(int robots);  // the 16 header bytes
// One targets.csv row per robot at time t: p*_i(t).
void append_targets_csv(std::string& out, double t, const Scenario& sc, const std::vector<Vec3>& p_star_W);

// ---- readers: throw InputError naming the file and line ----
struct TrajectoryData {
  std::vector<double> t;               // [s] recorded times, increasing
  std::vector<std::vector<Vec3>> p_W;  // [record][robot] positions
  int last_line = 0;                   // where the last record is: its line (CSV), its number (binary)
};
// Both formats get the same checks: header, robot count and order, finite numbers, increasing
// times, no torn last record.
TrajectoryData read_trajectory(const std::filesystem::path& file, const Scenario& sc);
// targets.csv (p*(t) per record, in p_W), with the trajectory's checks.
TrajectoryData read_targets(const std::filesystem::path& file, const Scenario& sc);

struct MetricsData {
  std::vector<double> t, error, min_separation, min_clearance;
  int last_line = 0;  // the line of the last row
};
MetricsData read_metrics(const std::filesystem::path& file);

}  // namespace bfsim
