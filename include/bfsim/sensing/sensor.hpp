// The sensing stage: a SensorModel (immutable, owned by the Model) turns the physics state of a
// control tick into each follower's measurements. Whatever it remembers between ticks lives in
// a SensorState value inside the simulation State, and its randomness comes from the State's
// seeded streams, so a State can be copied and restored with its sensors.
#pragma once

#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "bfsim/model/formation.hpp"
#include "bfsim/sensing/measurement.hpp"
#include "bfsim/sim/random.hpp"

namespace bfsim {

// World queries a sensor may ask (implemented by the physics world): line of sight.
class WorldQuery {
 public:
  virtual ~WorldQuery() = default;
  // The first body (robot index) that the segment from `from_W` to `to_W` passes through,
  // ignoring robots `ignore_a` and `ignore_b` (pass -1 for none); nullopt when the segment is
  // clear.
  virtual std::optional<int> first_hit(const Vec3& from_W, const Vec3& to_W, int ignore_a,
                                       int ignore_b) const = 0;
};

struct SenseInput {
  double t = 0;                          // [s] time of the tick
  const std::vector<Vec3>* p_W = nullptr;  // [m] every robot's position, scenario order
  const WorldQuery* world = nullptr;     // line-of-sight queries
};

// Values a sensor model keeps between ticks. held[slot][k]: the last valid bearing of follower
// `slot` to its k-th graph neighbour (used when a bearing is undefined).
struct SensorState {
  std::vector<std::vector<Vec3>> held;
  bool operator==(const SensorState&) const = default;
};

struct SenseOutput {
  std::vector<std::vector<Measurement>> measured;  // per follower slot
  std::vector<std::pair<int, int>> undefined;      // (robot, neighbour) bearings held this tick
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
};

std::unique_ptr<SensorModel> make_sensor(const Scenario& sc);

}  // namespace bfsim
