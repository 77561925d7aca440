// The scenario file (schema v1): what a user writes, parsed and validated once.
// A Scenario never changes during a run; everything derived from it lives in Formation.
#pragma once

#include <array>
#include <Eigen/Core>
#include <cstdint>
#include <string_view>
#include <limits>
#include <memory>
#include <unordered_map>
#include <optional>
#include <string>
#include <vector>

#include "bfsim/core/error.hpp"
#include "bfsim/core/vec.hpp"
#include "bfsim/scenario/bound.hpp"
#include "bfsim/scenario/mesh.hpp"
#include "bfsim/scenario/sensing.hpp"

namespace bfsim {

enum class Role { leader, follower };
// How the physics moves a body, separate from its role in the formation: static bodies never
// move, kinematic ones are moved along a path (and push dynamic ones), dynamic ones are driven by
// their velocity motors and pushed by contacts.
enum class BodyKind { static_body, kinematic, dynamic };
enum class Shape { sphere, cylinder, box, mesh };
// A follower's dynamics (its plant, physics/dynamics.hpp): how its drive turns u_i into motion.
// omni: the paper's p_i' = S_i u_i on a force-limited omnidirectional velocity motor (default).
// unicycle: a differential-drive robot (d = 2) driven through the single-integrator-to-unicycle
//   map (physics/unicycle.hpp); its body turns about z, its wheels resist sideways motion.
// A new kind: its enumerator here and in kDynamicsKinds (the names the reader accepts), its two
// cases in physics/dynamics.hpp, and its own file src/physics/<kind>.cpp.
enum class DynamicsKind : std::uint8_t { omni, unicycle };
inline constexpr DynamicsKind kDynamicsKinds[] = {DynamicsKind::omni, DynamicsKind::unicycle};

// robots[].dynamics of kind unicycle (docs/bodies.md "Differential-drive robots"). The robot's position
// (its body's centre: start, target, bearings, errors, clearance) is its controlled point, `offset`
// ahead of the wheel axle; the axle's sideways speed is what the wheels' friction resists.
struct UnicycleSpec {
  double offset = 0.05;  // [m] axle to controlled point, > 0
  double max_speed = std::numeric_limits<double>::infinity();      // [m/s] |forward speed| of the axle
  double max_turn_rate = std::numeric_limits<double>::infinity();  // [rad/s] |yaw rate|
  double friction = 0.8;  // wheel-floor friction coefficient mu: sideways force <= mu m g (g = 9.81)
  // [N m] turning torque limit; default max_force x the body's radius (wheels at its rim)
  std::optional<double> max_torque;
};

const char* to_string(Role r);
const char* to_string(BodyKind k);  // static | kinematic | dynamic
const char* to_string(Shape s);     // sphere | cylinder | box | mesh
const char* to_string(DynamicsKind k);  // omni | unicycle

// The built-in laws' names; controller.law may name any law in the registry (control/registry.hpp).
inline constexpr const char* kFiniteTimeLaw = "finite_time";
inline constexpr const char* kProportionalLaw = "proportional";
inline constexpr const char* kTrackingLaw = "tracking";  // PI bearing-only law (control/law.hpp)

// How a leader moves (robots[].motion): a kinematic body driven along a path, never teleported.
// Each kind but none is one entry of the motion table (src/scenario/motion_kinds.cpp), its code
// in src/scenario/motions/<kind>.cpp: name, reading, writing, checks, position(t).
enum class MotionKind { none, velocity, waypoints, circle, ellipse };
inline constexpr MotionKind kMotionKinds[] = {MotionKind::velocity, MotionKind::waypoints, MotionKind::circle,
                                               MotionKind::ellipse};
struct Waypoint {
  double t = 0;             // [s]
  Vec3 p_W = Vec3::Zero();  // [m]
};
struct LeaderMotion {
  MotionKind kind = MotionKind::none;
  Vec3 velocity_W = Vec3::Zero();   // [m/s] velocity: p(t) = start + v t
  std::vector<Waypoint> waypoints;  // waypoints: held before the first and after the last
  bool smooth = false;              // waypoints: C1 cubic Hermite instead of piecewise linear
  Vec3 centre_W = Vec3::Zero();     // [m] circle, ellipse: centre (start lies on the path)
  double radius = 0;                // [m] circle
  double period = 0;                // [s] circle, ellipse: one turn; > 0 counter-clockwise, < 0 clockwise
  std::array<double, 2> semi_axes{};  // [m] ellipse: along x and y (in the plane z = start z)
  bool present() const { return kind != MotionKind::none; }
  // [m] where the motion puts a leader that starts at start_W, at t [s] (start_W without motion).
  Vec3 position(const Vec3& start_W, double t) const;
};

// A team-level maneuver (maneuver:): every leader moves about the leaders' centroid c0 at t = 0,
//   p_l(t) = c0 + v tau + (1 + s tau) R(w tau) (p_l(0) - c0),  tau = clamp(t - from, 0, until - from),
// R a rotation about z. Translation and scaling keep every g*_ij; rotation turns g*_ij(t) = R g*_ij(0).
struct ManeuverSpec {
  bool present = false;
  Vec3 translate_W = Vec3::Zero();  // [m/s] v
  double scale_rate = 0;            // [1/s] s: the scale is 1 + s tau
  double rotate_deg_s = 0;          // [deg/s] w, about z (d = 3: about the z axis through c0)
  double from = 0;                  // [s]
  double until = std::numeric_limits<double>::infinity();  // [s]
};

struct RobotSpec {
  std::string name;
  Role role = Role::follower;
  Vec3 start_W = Vec3::Zero();   // [m] p_i(0)
  Vec3 target_W = Vec3::Zero();  // [m] p*_i; a leader's target is its start
  Vec3 S = Vec3::Ones();         // diagonal of the plant S_i, eq. (7); unused axes stay 1
  Vec3 S_model = Vec3::Ones();   // the controller's belief about S_i (default: S); U_i = S_model^-1
  double mass = 1.0;             // [kg]
  // Body (all optional; absent: the defaults below, resolved by Scenario::body_of() and shape_of() below).
  std::optional<BodyKind> body;  // default: static for leaders, dynamic for followers
  std::optional<Shape> shape;    // default: cylinder (d = 2, upright) or sphere (d = 3)
  std::optional<double> radius;  // [m] default collision.radius (sphere, cylinder)
  std::optional<Vec3> size;      // [m] box edge lengths (x, y, z); default 2 radius each
  // shape: mesh — an OBJ or STL file in metres, body frame (scenario/mesh.hpp). The reader resolves
  // a relative path against the scenario file's folder, then the working directory, and keeps
  // the absolute path of the file it found (as written when it found none).
  std::optional<std::string> mesh;
  std::optional<Vec3> color;     // display colour, RGB in [0, 1]; default by role (scenario/classes.hpp)
  // Sensing and drive (optional).
  std::optional<Vec3> heading;   // camera axis, unit (d = 2: from `heading: DEG`); default +x
  double max_speed = std::numeric_limits<double>::infinity();  // [m/s] cap on the commanded speed
  DynamicsKind dynamics = DynamicsKind::omni;  // `dynamics: {kind: omni}` (followers)
  UnicycleSpec unicycle;                       // dynamics: {kind: unicycle, ...}
  std::optional<double> max_force;  // [N] per axis; default physics.max_force
  std::optional<double> motor_tau;  // [s] velocity-motor time constant; default physics.motor_tau
  // Motion (optional): a leader's path; a follower's velocity at t = 0.
  LeaderMotion motion = {};             // leaders only; makes the leader a kinematic body
  std::optional<Vec3> start_velocity = std::nullopt;  // [m/s] followers (dynamic bodies): v_i(0)
};

// How the finite-time law spends its last ticks before T (docs/sampled_data.md): `none` is the
// paper's law as printed; `chebyshev` hands the last finish_ticks ticks to a Chebyshev
// semi-iteration sized from the linearised loop's spectrum (design data only).
enum class Finish { none, chebyshev };

struct ControllerSpec {
  std::string law = kFiniteTimeLaw;  // a name in the law registry
  double a = 0;     // [1/s]-like gain, eq. (9)
  double b = 0;     // gain on mu_dot/mu, eq. (9)
  double h = 0;     // exponent of mu, eq. (8)
  double T = 0;     // [s] user-chosen convergence time
  double tick = 0;  // [s] controller period (zero-order hold between ticks)
  double max_gain = std::numeric_limits<double>::infinity();  // cap on a + b mu_dot/mu
  // max_gain: auto — resolved, when the model is made, to the gain at which every mode of the
  // linearised sampled loop contracts fastest (model/sampled_data.hpp); then false, max_gain set.
  bool max_gain_auto = false;
  Finish finish = Finish::none;
  long finish_ticks = 0;  // ticks of the finish before T; 0 = auto (resolved with the model)
  std::optional<double> ki = std::nullopt;  // [m/s^2] integral gain of the tracking law (default: a, per second)
};

struct CollisionSpec {
  double gamma = 0;   // [m] centre-to-centre bound of condition (13)
  double radius = 0;  // [m] robot body radius
};

struct PhysicsSpec {
  double step = 1.0 / 200.0;  // [s] Bullet step
  double max_force = 50.0;    // [N] per axis, velocity-motor saturation
  double motor_tau = 0.02;    // [s] velocity-motor time constant
  double height = 0.0;        // [m] cylinder height for d = 2 (0 = 2 * radius)
};

// Optional pass/fail expectations used by `bfsim test`.
struct Expectation {
  std::optional<double> convergence_time_max;
  std::optional<double> error_at_T_max;
  std::optional<double> error_final_max;
  std::optional<double> min_separation_min;
  std::optional<double> min_clearance_min;
  std::optional<double> max_control_norm_max;
  std::optional<long> contacts_max;
  std::optional<long> gamma_violations_max;
  // convergence_time_max written in terms of T ("1.02*T"): then convergence_time_max holds its
  // value at the file's T (after --set) and `bfsim test` evaluates it at the run's T.
  std::optional<RelativeBound> convergence_time_relative;
  bool empty() const;

  // The checks by their schema names: one table for reading, writing and evaluating.
  struct Number {
    const char* key;
    std::optional<double> Expectation::*field;
  };
  struct Count {
    const char* key;
    std::optional<long> Expectation::*field;
  };
  static constexpr Number kNumbers[] = {{"convergence_time_max", &Expectation::convergence_time_max},
                                        {"error_at_T_max", &Expectation::error_at_T_max},
                                        {"error_final_max", &Expectation::error_final_max},
                                        {"min_separation_min", &Expectation::min_separation_min},
                                        {"min_clearance_min", &Expectation::min_clearance_min},
                                        {"max_control_norm_max", &Expectation::max_control_norm_max}};
  static constexpr Count kCounts[] = {{"contacts_max", &Expectation::contacts_max},
                                      {"gamma_violations_max", &Expectation::gamma_violations_max}};
};

// Static world geometry (obstacles:, arena:): bodies that never move, which robots collide with,
// which hide bearings under occlusion and which the clearance monitor measures against
// (StaticBody, scenario/body_shape.hpp: static_bodies() resolves these into shapes at poses).
struct ObstacleSpec {
  std::string name;
  Shape shape = Shape::box;         // box | cylinder | sphere | mesh
  Vec3 position_W = Vec3::Zero();   // [m] the shape's centre (d = 2: z = 0, in the robots' plane)
  double yaw_deg = 0;               // [deg] about z
  Vec3 size = Vec3::Zero();         // [m] box: edge lengths (x, y, z), three entries in either d
  double radius = 0;                // [m] cylinder, sphere
  std::optional<double> height;     // [m] cylinder along z; default kObstacleHeight (d = 2 only)
  std::string mesh;                 // mesh: the file, resolved as robots[].mesh
};
// arena: {min, max}: four box walls whose inner faces bound the region (d = 2 only).
struct ArenaSpec {
  bool present = false;
  Vec3 min_W = Vec3::Zero(), max_W = Vec3::Zero();  // [m]
};

struct Edge {
  int i = 0;  // tail: e_k = p_j - p_i, eq. (4)
  int j = 0;  // head
};

// Where the fields of a Scenario were written. Filled by the YAML reader; optional: a Scenario
// built in C++ has an empty map and validate() then reports {source, 0, 0}. Keys are the dotted
// field paths messages use ("controller.T", "robots.F1.start", "robots.F1.start[0]",
// "robots[2].name", "graph.edges[3]"); values are file, line and column, or the --set argument
// that supplied the value.
class SourceMap {
 public:
  std::optional<Location> find(const std::string& path) const;
  bool has(const std::string& path) const { return lookup(path) != nullptr; }
  bool empty() const { return sites_.empty(); }
  std::size_t size() const { return sites_.size(); }  // sites recorded (a path noted twice: two)
  // Records where `path` was written; the first location recorded for a path wins.
  void note(const std::string& path, const Location& where) { note(path, where.file, where.line, where.column); }
  void note(std::string_view path, std::string_view file, int line, int column);
  // Room for `paths` paths of about `path_bytes` bytes in all, so that noting them never regrows.
  void reserve(std::size_t paths, std::size_t path_bytes);

 private:
  // Compact on purpose: a 100 000-robot scenario records ~1.4 million paths. One string holds
  // every path back to back and an array the sites, in recording order (two allocations; a
  // node-based map took ~50 MB in ~280 000 small blocks at 10 000 robots, and the heap they
  // fragmented slowed the physics built after them by up to 30 %: tools/bench_sim.cpp). Noting is
  // two appends; a lookup scans (source_map.cpp says why).
  struct Site {
    std::uint32_t file;        // index in files_
    std::uint32_t key_offset;  // the path: keys_[key_offset, key_offset + key_size)
    std::uint32_t key_size;
    int line;
    int column;
  };
  const Site* lookup(const std::string& path) const;
  std::vector<std::string> files_;  // the distinct file names: the scenario file, --set arguments
  std::string keys_;
  std::vector<Site> sites_;  // in recording order
};

struct Scenario {
  std::string source;  // file path the scenario came from (for messages), kept as given
  std::string name;
  std::string description;
  std::uint64_t seed = 0;  // run seed: every random stream derives from it (sim/random.hpp)
  int dimension = 2;      // d
  double duration = 0;    // [s] simulated time
  ControllerSpec controller;
  CollisionSpec collision;
  PhysicsSpec physics;
  int record_every = 1;        // trajectory stride in control ticks
  bool record_binary = false;  // record.format: binary -> trajectory.bin instead of .csv
  double tolerance = 1e-3;     // [m] convergence tolerance on ||p - p*||
  bool complete_graph = false; // graph: complete
  std::vector<Edge> edges;     // undirected, each stored once with the orientation given
  std::vector<RobotSpec> robots;
  Expectation expect;
  SensingSpec sensing;
  std::vector<DisturbanceSpec> disturbances;
  ManeuverSpec maneuver;  // optional team maneuver (exclusive with robots[].motion)
  std::vector<ObstacleSpec> obstacles;  // optional static bodies
  ArenaSpec arena;                      // optional walls around the region
  SourceMap locations;  // filled by the reader (optional, see SourceMap)

  // Where `path` was written: its recorded location, else that of `fallback` (if given and
  // recorded), else {source, 0, 0}.
  Location location_of(const std::string& path, const std::string& fallback = "") const;

  int n() const { return static_cast<int>(robots.size()); }
  long ticks_per_step_ratio() const;  // physics steps per control tick
  bool finite_time() const { return controller.law == kFiniteTimeLaw; }
  // Some leader moves: a robots[].motion or a maneuver (formation/motion.hpp gives the paths).
  bool leaders_move() const;

  // Robot i's body with the defaults resolved.
  BodyKind body_of(int i) const;
  Shape shape_of(int i) const;
  double radius_of(int i) const;      // [m] sphere / cylinder radius (box: half its x edge;
                                      // mesh: its bounding radius)
  Vec3 box_size_of(int i) const;      // [m] box edge lengths
  double cylinder_height_of(int i) const;  // [m]
  // [m] radius of the smallest centred sphere (d = 3) or disc (d = 2, in the plane) holding the
  // body: two bodies whose centres are farther apart than the sum cannot touch.
  double bounding_radius(int i) const;
  // Every robot has the same shape and size, and it is not a mesh (a mesh team always takes the
  // clearance monitor's exact mixed-body path).
  // Robot i turns: a unicycle (d = 2) with a dynamic body, whose drive sets its yaw rate. The one
  // rule for the Model's turning list, the World's free rotation and the camera's turning axis.
  bool turns(int i) const;
  // Some robot turns (trajectory.csv has `yaw`).
  bool has_unicycles() const;
  bool uniform_bodies() const;
  // shape: mesh — the robot's mesh, read once per process (scenario/mesh.hpp; throws MeshError).
  std::shared_ptr<const TriangleMesh> mesh_of(int i) const;
  double max_force_of(int i) const;  // [N] the robot's own, else physics.max_force
  double motor_tau_of(int i) const;  // [s] the robot's own, else physics.motor_tau
};

// One command-line override "dotted.path=yaml-value".
struct Override {
  std::string text;
};

// Read + validate() (scenario/validate.hpp). Throws InputError (one line: FILE:LINE:COL: FIELD: problem).
Scenario load_scenario(const std::string& path, const std::vector<Override>& overrides = {});
Scenario parse_scenario(const std::string& yaml_text, const std::string& source,
                        const std::vector<Override>& overrides = {});

// The scenario as a schema-v1 file, every field explicit (overrides applied): a run folder keeps
// it as scenario.yaml so renders and reruns never depend on the original file.
std::string scenario_yaml(const Scenario& sc);

}  // namespace bfsim
