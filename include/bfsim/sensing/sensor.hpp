// The sensing stage: a SensorModel (immutable, owned by the Model) turns the physics state of a
// control tick into each follower's measurements. Whatever it remembers between ticks lives in
// a SensorState value inside the simulation State, and its randomness comes from the State's
// seeded streams, so a State can be copied and restored with its sensors.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "bfsim/formation/formation.hpp"
#include "bfsim/physics/query.hpp"
#include "bfsim/sensing/measurement.hpp"
#include "bfsim/sensing/noise.hpp"
#include "bfsim/core/random.hpp"

namespace bfsim {

// A second thread a sensor may hand part of a tick's work to (simulate()'s worker with two
// threads, idle while the sensors run).
class SideThread {
 public:
  virtual ~SideThread() = default;
  // Starts `job` on the second thread; `job` must live until join().
  virtual void fork(const std::function<void()>& job) = 0;
  // Waits for the job and rethrows what it threw.
  virtual void join() = 0;
};

// Runs `beside` on the side thread and `here` on this one, and returns once both are done: what
// `here` threw is rethrown after the side job has ended, else what the side job threw.
void run_beside(SideThread& side, const std::function<void()>& beside, const std::function<void()>& here);

struct SenseInput {
  double t = 0;                          // [s] time of the tick
  long tick = 0;                         // its index: with the seed and the edge, it keys the draws
  const std::vector<Vec3>* p_W = nullptr;  // [m] every robot's position, scenario order
  const WorldQuery* world = nullptr;     // line-of-sight queries
  // [rad] every robot's true yaw (State::yaw), or nullptr: a body-mounted camera's axis and
  // frame turn with a unicycle robot.
  const std::vector<double>* yaw = nullptr;
  SideThread* side = nullptr;            // a second thread, or none
};

// Why an edge has (or has no) reading at a tick. Dropout is counted, not logged per tick.
enum class SenseReason { visible, range, fov, occluded, switched_in, switched_out, dropout };
const char* to_string(SenseReason r);

// One candidate edge of a follower and its status at the last tick.
struct EdgeStatus {
  int neighbour = -1;
  SenseReason reason = SenseReason::visible;
  bool operator==(const EdgeStatus&) const = default;
};

// The camera's classification of one graph edge of one follower at a tick (scratch of sense()).
struct EdgeSense {
  SenseReason why = SenseReason::visible;
  bool pending = false;    // in view and in range; line of sight still to be decided
  bool undefined = false;  // no bearing (the robots coincide): `truth` is the held one
  std::optional<Bearing> truth;  // true bearing g_ij
  std::optional<Bearing> g;      // exact reading of `truth` (no noise, no bias), when seen
  double err2 = 0;               // [rad^2] squared angle between g and truth
};

// A change of an edge's visibility (sensing.csv).
struct EdgeChange {
  int robot = -1, neighbour = -1;
  bool visible = false;
  SenseReason reason = SenseReason::visible;
};

// Values a sensor model keeps between ticks (all of it is part of the simulation State).
struct SensorState {
  // held[slot][k]: the last valid bearing of follower `slot` to its k-th graph neighbour (used
  // when a bearing is undefined because two robots coincide).
  std::vector<std::vector<Vec3>> held;
  // Camera model: every candidate edge's status at the last tick, per slot, by neighbour.
  std::vector<std::vector<EdgeStatus>> edges;
  bool started = false;  // the t = 0 statuses have been reported
  // Latency: the measurements of the last `latency / tick` ticks, oldest first.
  std::vector<std::vector<std::vector<Measurement>>> delay_line;
  // The sensed graph (undirected pairs with a reading) and its lambda_min(B_ff).
  std::vector<std::pair<int, int>> sensed_graph;
  double lambda_min_sensed = 0;
  // The (min, max) pairs of the last tick's readings in the order they were taken (sensed_graph
  // is them sorted and unique): the same sequence at the next tick means the same graph.
  std::vector<std::pair<int, int>> sensed_raw;
  bool operator==(const SensorState&) const = default;
};

struct SenseOutput {
  std::vector<std::vector<Measurement>> measured;  // per follower slot
  std::vector<std::pair<int, int>> undefined;      // (robot, neighbour) bearings held this tick
  // Camera model only (empty / zero for the ideal sensor):
  std::vector<EdgeChange> changes;  // edges whose status changed this tick (all of them at t = 0)
  long readings = 0;                // measurements delivered with a bearing
  long missing_range = 0, missing_fov = 0, missing_occluded = 0, missing_dropout = 0;
  double bearing_error_rms = 0;     // [rad] between measured and true bearings, over the readings
  int min_visible = 0;              // fewest readings any follower got
  bool graph_changed = false;       // the sensed graph differs from the last tick's
  double lambda_min_sensed = 0;     // lambda_min(B_ff) of the sensed graph
  // The frame of every bearing in `measured` (one per output, nothing per reading; world for
  // every sensor today). A producer of body-frame readings also fills attitude_WB[slot], each
  // follower's estimated attitude R_WB (body to world) for the readings it delivers.
  Frame frame = Frame::world;
  std::vector<Mat3> attitude_WB;
  // Scratch of the camera model, kept here so that a tick allocates nothing (no meaning outside
  // sense()).
  std::vector<EdgeStatus> now_scratch;
  std::vector<std::pair<int, int>> raw_scratch, graph_scratch;
  std::vector<std::uint8_t> los_scratch;
  std::vector<EdgeSense> edge_scratch;             // per (slot, k), slot by slot
  std::vector<Vec3> axis_scratch;                  // per robot: the camera axis this tick
  std::vector<std::size_t> offset_scratch, deferred_scratch;
};

class SensorModel {
 public:
  virtual ~SensorModel() = default;
  virtual SensorState initial_state(const Formation& f) const = 0;
  virtual void sense(const Formation& f, const SenseInput& in, SensorState& state,
                     RandomStreams& rng, SenseOutput& out) const = 0;
};

// Exact bearings to every graph neighbour at every tick (the paper's assumption). When two
// robots coincide the bearing is undefined; the sensor then reports its last valid reading (at
// t = 0 starts are validated apart, so one always exists) and lists the pair in `undefined`.
class IdealBearingSensor final : public SensorModel {
 public:
  SensorState initial_state(const Formation& f) const override;
  void sense(const Formation& f, const SenseInput& in, SensorState& state, RandomStreams& rng,
             SenseOutput& out) const override;

 private:
  // Slots [begin, end): their readings, and their undefined bearings appended to `undefined`.
  void sense_slots(const Formation& f, const SenseInput& in, SensorState& state, SenseOutput& out,
                   std::size_t begin, std::size_t end, std::vector<std::pair<int, int>>& undefined) const;
};

// Followers from which the ideal sensor and the control law of a tick, given a SideThread, split
// the followers over both threads (sim/step.cpp): below it, a hand-over costs more than the half
// it saves (at 100 000 robots the two take ~10 ms a tick on one thread).
inline constexpr std::size_t kIdealSplitFollowers = 4096;

// Followers from which the camera, given a SideThread and occlusion, splits its per-edge
// classification over both threads: below it, handing the work over costs more than it wins.
inline constexpr std::size_t kCameraSplitFollowers = 256;
// The share of the edges the calling thread classifies when split: it also takes them through
// the ordered pass (draws, sums, rows) while the side thread classifies the rest.
inline constexpr double kCameraMainShare = 0.4;

// A camera: bearing noise (von Mises-Fisher or Gaussian angle), bias, dropout, latency, range,
// field of view about each robot's heading, occlusion by other bodies, and topology switching
// (the paper's Remark 3), as configured by the scenario's sensing block (scenario/sensing.hpp).
class CameraSensor final : public SensorModel {
 public:
  CameraSensor(const Scenario& sc, const Formation& f);
  SensorState initial_state(const Formation& f) const override;
  void sense(const Formation& f, const SenseInput& in, SensorState& state, RandomStreams& rng,
             SenseOutput& out) const override;

 private:
  // `los`: the pair's line of sight this tick, shared with the opposite robot's query (0 unknown,
  // 1 clear, 2 blocked), or nullptr.
  SenseReason classify(int i, int j, const std::vector<Vec3>& p, const std::vector<Vec3>& axes,
                       const WorldQuery* world, std::uint8_t* los, int lane = 0) const;
  // Range and field of view only (visible: in both).
  // `axes`: every robot's camera axis this tick (axes_now()).
  SenseReason in_view(int i, int j, const std::vector<Vec3>& p, const std::vector<Vec3>& axes) const;
  // The same given e = p[j] - p[i] [m] and dist = e.norm() [m].
  SenseReason in_view(int i, const Vec3& e, double dist, const std::vector<Vec3>& axes) const;
  // The camera axes at this tick: the fixed headings, or with turning robots (unicycles) theirs
  // turned with the body, (cos yaw, sin yaw), written into out.axis_scratch.
  const std::vector<Vec3>& axes_now(const SenseInput& in, SenseOutput& out) const;
  // Line of sight of an edge in view (visible or occluded), as classify() decides it.
  // `memo`: the graph edge's index (WorldQuery::blocked), or -1.
  SenseReason line_of_sight(int i, int j, const std::vector<Vec3>& p, const WorldQuery& world,
                            std::uint8_t* los, int lane, int memo = -1) const;
  // Classifies the graph edges of slots s0 .. s1 - 1 into out.edge_scratch (thread `lane`); an
  // edge in view whose other end is a follower of a slot below s0 is left pending (its line of
  // sight is decided after that follower's, as on one thread), its index in `deferred`. `axes`:
  // the camera axes of this tick (axes_now()).
  void classify_slots(const Formation& f, const SenseInput& in, SensorState& st, SenseOutput& out,
                      const std::vector<Vec3>& axes, std::size_t s0, std::size_t s1, int lane,
                      std::vector<std::size_t>& deferred) const;
  Bearing perturb(const Bearing& g, KeyedDraws&& draws) const;

  SensingSpec spec_;
  int d_ = 2;
  double tick_ = 0;
  std::vector<Vec3> heading_;      // per robot, unit
  std::vector<int> turning_;       // robots whose camera turns with them (unicycles)
  std::vector<Vec3> p_star_;       // [m] targets (g* of switched-in edges)
  double cos_half_fov_ = -1;
  long latency_ticks_ = 0;
  double nonunique_threshold_ = 0;
  const NoiseBehaviour* noise_ = nullptr;  // the behaviour of spec_.noise (sensing/noise.hpp)
  bool exact_ = false;  // no noise drawn and no bias: readings are the true bearings
};

// g_W = R_WB g_B: a bearing read in a robot's body frame, in the world frame (renormalised).
Bearing body_to_world(const Bearing& g_B, const Mat3& R_WB);
// R_WB of a robot whose body x axis points at heading psi [rad] about z (d = 2).
Mat3 planar_attitude(double psi);
// The one place where body-frame readings become the world-frame ones the laws use, called on
// every sensor's output before the law: rotates each reading of slot s by out.attitude_WB[s] and
// sets out.frame = world. A world-frame output is left as it is (one comparison a tick).
void express_in_world(SenseOutput& out);

// The sensor models by name, as one table (src/sensing/sensor.cpp): make_sensor() takes the
// first entry whose rule selects the scenario; the last entry selects every scenario. Adding a
// sensor: its class in its own file and one entry, placed before those it should win over.
struct SensorEntry {
  const char* name;
  bool (*selects)(const Scenario& sc);
  std::unique_ptr<SensorModel> (*make)(const Scenario& sc, const Formation& f);
};
std::span<const SensorEntry> sensor_models();
const SensorEntry& sensor_entry_for(const Scenario& sc);

// The camera when the scenario has a sensing block, else the ideal sensor.
std::unique_ptr<SensorModel> make_sensor(const Scenario& sc, const Formation& f);

// lambda_min of B_ff for the graph with the given undirected edges and the formation's target
// bearings (sparse beyond the dense limit, like the formation's own).
double lambda_min_for_edges(const Formation& f, const std::vector<std::pair<int, int>>& edges);

}  // namespace bfsim
