// The scenario's sensing and disturbance blocks (schema v1 additions, every field optional):
// what a follower's camera gives its law, and the external forces on the bodies. Absent blocks
// mean the paper's assumptions: exact bearings to every graph neighbour, no forces.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "bfsim/core/frame.hpp"

namespace bfsim {

enum class NoiseModel { none, vmf, angle, uniform };
enum class Switching { none, nearest };

struct SensingSpec {
  NoiseModel noise = NoiseModel::none;
  double kappa = 0;      // von Mises-Fisher concentration (noise: vmf); d = 2: von Mises on the angle
  double sigma_deg = 0;  // [deg] angle noise standard deviation (noise: angle)
  // [deg] noise: uniform. d = 2: the angle is perturbed by a uniform draw in [-W, W]; d = 3: the
  // reading is turned by an angle uniform in [0, W] towards a uniformly random tangent direction
  // (a rotation about a uniformly random axis normal to it).
  double half_width_deg = 0;
  double bias_deg = 0;   // [deg] constant rotation of every reading (d = 2; d = 3: about z)
  double dropout = 0;    // probability a reading is missing, per edge and tick
  double latency = 0;    // [s] readings are this old: a whole multiple of controller.tick
  double range_min = 0;  // [m] sensing distance, centre to centre
  double range_max = std::numeric_limits<double>::infinity();
  double fov_deg = 360;  // [deg] field of view centred on each robot's heading
  bool occlusion = false;  // another robot's body on the line of sight hides the neighbour
  Switching switching = Switching::none;  // Remark 3: gain visible neighbours when own are hidden
  int min_neighbours = 1;                 // for switching
  // The frame the cameras read in (sensing.frame). body: each reading is taken in its robot's
  // body frame (turned by the robot's true heading, its yaw) and turned back into the world by
  // the robot's estimated heading (compass below) before the law sees it.
  Frame frame = Frame::world;
  // The robot's estimate of its own heading (sensing.compass; frame: body only):
  //   psi_hat(t) = psi(t) + bias + drift t + N(0, sigma^2)  (a fresh draw per robot and tick,
  // stream `compass`). Perfect by default: then frame: body gives frame: world's run bit for bit.
  struct Compass {
    double bias_deg = 0;     // [deg]
    double sigma_deg = 0;    // [deg] white noise per tick
    double drift_deg_s = 0;  // [deg/s] grows linearly from t = 0
    bool perfect() const { return bias_deg == 0 && sigma_deg == 0 && drift_deg_s == 0; }
  } compass;

  bool present = false;  // the scenario has a sensing block (outputs gain the sensing columns)
};

const char* to_string(NoiseModel m);  // none | vmf | angle | uniform
const char* to_string(Switching s);   // none | nearest

enum class DisturbanceKind { constant, step, impulse, sine, white };
const char* to_string(DisturbanceKind k);

// An external force on follower bodies, applied in Bullet every physics step.
struct DisturbanceSpec {
  DisturbanceKind kind = DisturbanceKind::constant;
  std::vector<int> robots;  // robot indices; empty: every follower ("robots: all")
  Eigen::Vector3d force = Eigen::Vector3d::Zero();      // [N] constant, step
  double from = 0, until = std::numeric_limits<double>::infinity();  // [s] step (and others' window)
  double t = 0;                                         // [s] impulse time
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();    // [N s] impulse
  Eigen::Vector3d amplitude = Eigen::Vector3d::Zero();  // [N] sine
  double period = 1;                                    // [s] sine
  double sigma = 0;                                     // [N] white, per axis, seeded
};

}  // namespace bfsim
