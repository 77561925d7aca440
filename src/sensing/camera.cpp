#include <Eigen/Geometry>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <functional>
#include <numbers>

#include "bfsim/sensing/compass.hpp"
#include "bfsim/sensing/noise.hpp"
#include "bfsim/sensing/sensor.hpp"

namespace bfsim {

const char* to_string(SenseReason r) {
  switch (r) {
    case SenseReason::visible: return "visible";
    case SenseReason::range: return "range";
    case SenseReason::fov: return "fov";
    case SenseReason::occluded: return "occluded";
    case SenseReason::switched_in: return "switched_in";
    case SenseReason::switched_out: return "switched_out";
    case SenseReason::dropout: return "dropout";
  }
  return "visible";
}

namespace {

constexpr double kDeg = std::numbers::pi / 180;

bool seen(SenseReason r) { return r == SenseReason::visible || r == SenseReason::switched_in; }

Vec3 rotate_z(const Vec3& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
}

}  // namespace

double lambda_min_for_edges(const Formation& f, const std::vector<std::pair<int, int>>& edges) {
  // The formation's own graph, edge for edge in its order (a sensor that sees every edge of a
  // sorted graph, as at the start of most runs): the same B_ff as build_formation's, whose
  // lambda_min it computed with the same solver and dense limit, so the same value without a
  // second eigensolve (at 10 000 robots, most of an occluded 2 s run's extra cost).
  const bool formation_graph =
      edges.size() == f.edges.size() &&
      std::equal(edges.begin(), edges.end(), f.edges.begin(),
                 [](const std::pair<int, int>& a, const Edge& e) { return a.first == e.i && a.second == e.j; });
  if (formation_graph) return std::max(0.0, f.uniqueness.lambda_min_Bff);
  return std::max(0.0, lambda_min_psd(follower_block(f, edges), 400));
}

CameraSensor::CameraSensor(const Scenario& sc, const Formation& f)
    : spec_(sc.sensing), d_(sc.dimension), tick_(sc.controller.tick), p_star_(f.p_star_W) {
  for (const RobotSpec& r : sc.robots) heading_.push_back(r.heading ? r.heading->normalized() : Vec3::UnitX());
  for (int i = 0; i < sc.n(); ++i) {
    if (sc.turns(i)) turning_.push_back(i);
  }
  cos_half_fov_ = spec_.fov_deg >= 360 ? -2.0 : std::cos(spec_.fov_deg / 2 * kDeg);
  latency_ticks_ = std::lround(spec_.latency / tick_);
  nonunique_threshold_ = f.uniqueness.threshold;
  noise_ = &noise_behaviour(spec_.noise);
  exact_ = (d_ == 2 ? !noise_->angle_2d : !noise_->direction_3d) && spec_.bias_deg == 0;
}

SensorState CameraSensor::initial_state(const Formation& f) const {
  SensorState st = IdealBearingSensor().initial_state(f);
  st.edges.resize(f.followers.size());
  return st;
}

const std::vector<Vec3>& CameraSensor::axes_now(const SenseInput& in, SenseOutput& out) const {
  if (turning_.empty() || !in.yaw || cos_half_fov_ <= -1.5) return heading_;
  out.axis_scratch = heading_;
  for (const int i : turning_) out.axis_scratch[i] = Vec3(std::cos((*in.yaw)[i]), std::sin((*in.yaw)[i]), 0);
  return out.axis_scratch;
}

SenseReason CameraSensor::in_view(int i, int j, const std::vector<Vec3>& p, const std::vector<Vec3>& axes) const {
  return in_view(i, p[j] - p[i], (p[j] - p[i]).norm(), axes);
}

SenseReason CameraSensor::in_view(int i, const Vec3& e, double dist, const std::vector<Vec3>& axes) const {
  if (dist < spec_.range_min || dist > spec_.range_max) return SenseReason::range;
  if (cos_half_fov_ > -1.5 && dist > 0) {
    // Just inside the edge of the field of view counts as inside: cos compared with a tolerance
    // of a few ulps so that an edge exactly on the boundary is seen.
    if (axes[i].dot(e) / dist < cos_half_fov_ - 1e-15) return SenseReason::fov;
  }
  return SenseReason::visible;
}

SenseReason CameraSensor::line_of_sight(int i, int j, const std::vector<Vec3>& p, const WorldQuery& world,
                                        std::uint8_t* los, int lane, int memo) const {
  // `los`: this tick's line of sight of the pair, when the opposite robot's query already
  // settled it for both directions (0: not yet, 1: clear, 2: blocked).
  if (los && *los) return *los == 2 ? SenseReason::occluded : SenseReason::visible;
  bool symmetric = false;
  const bool hidden = world.blocked(p[i], p[j], i, j, los ? &symmetric : nullptr, lane, memo);
  if (los && symmetric) *los = hidden ? 2 : 1;
  return hidden ? SenseReason::occluded : SenseReason::visible;
}

SenseReason CameraSensor::classify(int i, int j, const std::vector<Vec3>& p, const std::vector<Vec3>& axes,
                                   const WorldQuery* world, std::uint8_t* los, int lane) const {
  const SenseReason why = in_view(i, j, p, axes);
  if (why != SenseReason::visible || !spec_.occlusion || !world) return why;
  return line_of_sight(i, j, p, *world, los, lane);
}

void CameraSensor::classify_slots(const Formation& f, const SenseInput& in, SensorState& st, SenseOutput& out,
                                  const std::vector<Vec3>& axes, std::size_t s0, std::size_t s1, int lane,
                                  std::vector<std::size_t>& deferred) const {
  const std::vector<Vec3>& p = *in.p_W;
  const bool exact = exact_;
  const bool occlusion = spec_.occlusion && in.world;
  for (std::size_t s = s0; s < s1; ++s) {
    const int i = f.followers[s];
    const auto& nbs = f.neighbors[i];
    EdgeSense* items = out.edge_scratch.data() + out.offset_scratch[s];
    for (std::size_t k = 0; k < nbs.size(); ++k) {
      const int j = nbs[k].j;
      EdgeSense& it = items[k];
      const Vec3 e = p[j] - p[i];
      const double dist = e.norm();  // [m]
      it.why = in_view(i, e, dist, axes);
      it.pending = false;
      if (it.why == SenseReason::visible && occlusion) {
        const int sj = f.follower_slot[j];
        if (sj >= 0 && static_cast<std::size_t>(sj) < s0) {
          it.pending = true;  // robot j's own query (another thread's) comes first
          deferred.push_back(out.offset_scratch[s] + k);
        } else {
          it.why = line_of_sight(i, j, p, *in.world, &out.los_scratch[nbs[k].edge], lane, nbs[k].edge);
        }
      }
      it.truth = Bearing::between(p[i], p[j], dist);
      it.undefined = !it.truth;
      if (it.truth) {
        st.held[s][k] = it.truth->g();
      } else {
        it.truth = Bearing::from_unit(st.held[s][k]);
      }
      if (exact && seen(it.why) && it.truth) {
        // Without noise and bias, perturb() draws nothing and returns the true bearing
        // renormalised: the same value, computed here without its branches. A bearing whose
        // squared norm is exactly 1 renormalises to itself (Eigen's normalized() divides by
        // sqrt(1) = 1), as half of them do.
        const Vec3& g = it.truth->g();
        if (g.squaredNorm() == 1.0) {
          it.g = it.truth;
        } else {
          it.g = *Bearing::from_unit(g.normalized());
        }
        const double c = it.g->g().dot(it.truth->g());
        it.err2 = !(c >= 1.0) ? std::pow(std::acos(std::clamp(c, -1.0, 1.0)), 2) : 0.0;  // acos(1) = 0
      }
    }
  }
}

Bearing CameraSensor::perturb(const Bearing& g, KeyedDraws&& rng) const {
  Vec3 v = g.g();
  if (d_ == 2) {
    double angle = spec_.bias_deg * kDeg;
    if (noise_->angle_2d) angle += noise_->angle_2d(spec_, rng);
    if (angle != 0) v = rotate_z(v, angle);
  } else {
    if (noise_->direction_3d) v = noise_->direction_3d(v, spec_, rng);
    if (spec_.bias_deg != 0) v = rotate_z(v, spec_.bias_deg * kDeg);
  }
  return *Bearing::from_unit(v.normalized());
}

void CameraSensor::sense(const Formation& f, const SenseInput& in, SensorState& st, RandomStreams& rng,
                         SenseOutput& out) const {
  const std::vector<Vec3>& p = *in.p_W;
  const int n = f.n;
  const std::size_t slots = f.followers.size();
  out.undefined.clear();
  out.changes.clear();
  out.readings = out.missing_range = out.missing_fov = out.missing_occluded = out.missing_dropout = 0;
  // Without noise and bias, perturb() draws nothing and returns the true bearing renormalised:
  // the same value, computed here without its branches.
  const bool exact = exact_;
  const std::vector<Vec3>& axes = axes_now(in, out);
  const bool body_frame = spec_.frame == Frame::body;
  // Readings go straight into the output rows (their capacity is kept from tick to tick), or,
  // with latency, into the newest entry of the delay line.
  std::vector<std::vector<Measurement>>* fresh = &out.measured;
  if (latency_ticks_ > 0) {
    if (static_cast<long>(st.delay_line.size()) > latency_ticks_) {
      // Recycle the entry that is about to leave the line (its rows keep their capacity).
      std::vector<std::vector<Measurement>> reuse = std::move(st.delay_line.front());
      st.delay_line.erase(st.delay_line.begin());
      st.delay_line.push_back(std::move(reuse));
    } else {
      st.delay_line.emplace_back();
    }
    fresh = &st.delay_line.back();
  }
  fresh->resize(slots);
  // Line of sight per graph edge this tick, shared by its two ends (classify()).
  std::vector<std::uint8_t>& los = out.los_scratch;
  if (spec_.occlusion) los.assign(f.edges.size(), 0);
  // Each graph edge's line of sight under its own memo key (WorldQuery::blocked).
  if (spec_.occlusion && in.world) in.world->memo_keys(f.edges.size());
  std::vector<std::pair<int, int>>& raw = out.raw_scratch;  // directed readings, in order
  raw.clear();

  // Classification (range, field of view, line of sight, true bearings, exact readings) of every
  // graph edge into out.edge_scratch; then, below, one pass in slot order for what depends on
  // the order (random draws, sums, rows, changes). Large teams split the first part over two
  // threads when there is a second one: slots 0 .. mid - 1 here, mid .. on the side thread.
  std::vector<std::size_t>& offset = out.offset_scratch;
  offset.resize(slots + 1);
  offset[0] = 0;
  for (std::size_t s = 0; s < slots; ++s) offset[s + 1] = offset[s] + f.neighbors[f.followers[s]].size();
  out.edge_scratch.resize(offset[slots]);
  std::vector<std::size_t>& deferred = out.deferred_scratch;
  deferred.clear();
  double err2 = 0;
  int min_visible = n;
  std::vector<EdgeStatus>& now = out.now_scratch;
  // The order-dependent pass over slots s_begin .. s_end - 1 (classified): random draws, sums,
  // rows, changes, in slot order.
  const auto ordered = [&](std::size_t s_begin, std::size_t s_end) {
    for (std::size_t s = s_begin; s < s_end; ++s) {
      const int i = f.followers[s];
      const auto& nbs = f.neighbors[i];
      now.clear();
      auto& row = (*fresh)[s];
      // A body-frame camera: its readings reach the law through the robot's compass, turned by
      // the compass error (compass.hpp); exactly 0 with a perfect compass.
      const double compass =
          body_frame ? compass_error(spec_.compass, in.t, KeyedDraws(rng.seed(), Stream::compass, static_cast<std::uint64_t>(i), 0,
                                                                     static_cast<std::uint64_t>(in.tick)))
                     : 0.0;
      // The graph's edges come first in every row, in their order, with their g*: a row that
      // already holds them (every tick but the first, as IdealBearingSensor's) gets its
      // readings written in place; switched-in edges follow.
      const bool in_place = row.size() >= nbs.size();
      if (in_place) {
        row.erase(row.begin() + static_cast<std::ptrdiff_t>(nbs.size()), row.end());
      } else {
        row.clear();
      }
      int visible = 0;
      // The reading of edge i -> j (nullopt: none), its draws and sums. `reading`: the exact
      // reading of `truth` already taken (no noise, no bias), or nullptr.
      auto deliver = [&](int j, const std::optional<Bearing>& truth, SenseReason why,
                         const EdgeSense* reading) -> std::optional<Bearing> {
        if (!seen(why) || !truth) return std::nullopt;
        // The draws of reading i -> j at this tick are its own (common random numbers, core/random.hpp).
        const auto key = [&](Stream purpose) {
          return KeyedDraws(rng.seed(), purpose, static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(j),
                            static_cast<std::uint64_t>(in.tick));
        };
        if (spec_.dropout > 0 && key(Stream::sensor_dropout).uniform() < spec_.dropout) {
          ++out.missing_dropout;
          return std::nullopt;
        }
        std::optional<Bearing> g;
        if (reading) {
          err2 += reading->err2;
          g = reading->g;
        } else {
          g = exact ? *Bearing::from_unit(truth->g().normalized()) : perturb(*truth, key(Stream::sensor_noise));
          const double c = g->g().dot(truth->g());
          if (!(c >= 1.0)) err2 += std::pow(std::acos(std::clamp(c, -1.0, 1.0)), 2);  // acos(1) = 0
        }
        ++out.readings;
        raw.emplace_back(std::min(i, j), std::max(i, j));
        if (compass != 0) g = *Bearing::from_unit(rotate_z(g->g(), compass).normalized());
        return g;
      };
      const EdgeSense* items = out.edge_scratch.data() + offset[s];
      for (std::size_t k = 0; k < nbs.size(); ++k) {
        const int j = nbs[k].j;
        const EdgeSense& it = items[k];
        const SenseReason why = it.why;
        now.push_back({j, why});
        if (it.undefined) out.undefined.push_back({i, j});
        if (seen(why)) ++visible;
        if (why == SenseReason::range) ++out.missing_range;
        if (why == SenseReason::fov) ++out.missing_fov;
        if (why == SenseReason::occluded) ++out.missing_occluded;
        std::optional<Bearing> g = deliver(j, it.truth, why, exact ? &it : nullptr);
        if (in_place) {
          row[k].g = g;
        } else {
          row.push_back({j, g, f.g_star_from(i, nbs[k])});
        }
      }
      if (spec_.switching == Switching::nearest && visible < spec_.min_neighbours) {
        // Remark 3: gain the nearest visible robots that are not graph neighbours, with g* from the
        // target formation, until min_neighbours are seen.
        std::vector<std::pair<double, int>> cand;
        for (int j = 0; j < n; ++j) {
          if (j == i) continue;
          if (std::any_of(nbs.begin(), nbs.end(), [j](const Neighbor& nb) { return nb.j == j; })) continue;
          const double dist = (p[j] - p[i]).norm();
          if (dist >= spec_.range_min && dist <= spec_.range_max) cand.emplace_back(dist, j);
        }
        std::sort(cand.begin(), cand.end());
        for (const auto& [dist, j] : cand) {
          if (visible >= spec_.min_neighbours) break;
          if (classify(i, j, p, axes, in.world, nullptr) != SenseReason::visible) continue;
          const auto g_star = Bearing::between(p_star_[i], p_star_[j]);
          const auto truth = Bearing::between(p[i], p[j]);
          if (!g_star || !truth) continue;
          now.push_back({j, SenseReason::switched_in});
          ++visible;
          std::optional<Bearing> g = deliver(j, truth, SenseReason::switched_in, nullptr);
          row.push_back({j, g, *g_star});
        }
      }
      min_visible = std::min(min_visible, visible);
      // Changes against the last tick (every edge at the first tick).
      const auto by_neighbour = [](const EdgeStatus& a, const EdgeStatus& b) { return a.neighbour < b.neighbour; };
      if (!std::is_sorted(now.begin(), now.end(), by_neighbour)) std::sort(now.begin(), now.end(), by_neighbour);
      auto& before = st.edges[s];
      if (!st.started) {
        for (const EdgeStatus& e : now) out.changes.push_back({i, e.neighbour, seen(e.reason), e.reason});
      } else if (before != now) {
        std::size_t a = 0, b = 0;
        while (a < before.size() || b < now.size()) {
          if (b == now.size() || (a < before.size() && before[a].neighbour < now[b].neighbour)) {
            // A switched-in edge no longer needed.
            out.changes.push_back({i, before[a].neighbour, false, SenseReason::switched_out});
            ++a;
          } else if (a == before.size() || now[b].neighbour < before[a].neighbour) {
            out.changes.push_back({i, now[b].neighbour, seen(now[b].reason), now[b].reason});
            ++b;
          } else {
            if (seen(before[a].reason) != seen(now[b].reason) || before[a].reason != now[b].reason) {
              out.changes.push_back({i, now[b].neighbour, seen(now[b].reason), now[b].reason});
            }
            ++a;
            ++b;
          }
        }
        before.assign(now.begin(), now.end());
      }
      if (!st.started) before.assign(now.begin(), now.end());
    }
  };

  const bool split = in.side && spec_.occlusion && in.world && slots >= kCameraSplitFollowers && in.world->lanes(2) == 2;
  if (split) {
    // This thread classifies slots 0 .. mid - 1 and takes them through the ordered pass while
    // the side thread classifies the rest (the first slots' draws come first in either order);
    // then the rest's ordered pass. Split by edges so that both threads are busy about as long
    // before the join: this one gets kCameraMainShare of them.
    const std::size_t mid = static_cast<std::size_t>(
        std::lower_bound(offset.begin(), offset.end(),
                         static_cast<std::size_t>(kCameraMainShare * static_cast<double>(offset[slots]))) -
        offset.begin());
    std::vector<std::size_t> none;  // slot 0 on: nothing waits for another thread
    run_beside(
        *in.side, [&] { classify_slots(f, in, st, out, axes, mid, slots, 1, deferred); },
        [&] {
          classify_slots(f, in, st, out, axes, 0, mid, 0, none);
          ordered(0, mid);
        });
    // The side thread's edges to robots of the first half, in its order: their line of sight
    // after the first half's queries (which may have settled it for both directions).
    for (const std::size_t e : deferred) {
      EdgeSense& it = out.edge_scratch[e];
      const std::size_t s = static_cast<std::size_t>(std::upper_bound(offset.begin(), offset.end(), e) - offset.begin()) - 1;
      const int i = f.followers[s];
      const Neighbor& nb = f.neighbors[i][e - offset[s]];
      it.why = line_of_sight(i, nb.j, p, *in.world, &los[nb.edge], 0, nb.edge);
      it.pending = false;
    }
    ordered(mid, slots);
  } else {
    classify_slots(f, in, st, out, axes, 0, slots, 0, deferred);
    ordered(0, slots);
  }

  st.started = true;
  out.bearing_error_rms = out.readings > 0 ? std::sqrt(err2 / static_cast<double>(out.readings)) : 0.0;
  out.min_visible = slots == 0 ? 0 : min_visible;

  // The sensed graph and its uniqueness, recomputed only when it changes. The same readings in
  // the same order as at the last tick are the same graph: no sort needed.
  out.graph_changed = st.sensed_graph.empty() || raw != st.sensed_raw;
  if (out.graph_changed) {
    std::vector<std::pair<int, int>>& graph = out.graph_scratch;
    graph.assign(raw.begin(), raw.end());
    std::sort(graph.begin(), graph.end());
    graph.erase(std::unique(graph.begin(), graph.end()), graph.end());
    out.graph_changed = graph != st.sensed_graph || st.sensed_graph.empty();
    if (out.graph_changed) {
      st.sensed_graph = graph;
      st.lambda_min_sensed = lambda_min_for_edges(f, graph);
    }
    st.sensed_raw.swap(raw);
  }
  out.lambda_min_sensed = st.lambda_min_sensed;

  // Latency: deliver the readings of `latency` ago (the oldest available during the first ticks).
  if (latency_ticks_ > 0) out.measured = st.delay_line.front();
}

}  // namespace bfsim
