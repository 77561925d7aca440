// The neighbour graph: edges with a bearing measured now solid, the others dashed and faint;
// edges a switching sensor added (not in the graph) solid purple. Without sensing.csv every
// edge counts as measured.
#include <algorithm>
#include <map>
#include <optional>
#include <utility>

#include "render/layer.hpp"

namespace bfsim::render {

namespace {

class GraphEdges final : public Layer {
 public:
  std::string name() const override { return "graph_edges"; }
  void draw(const Frame& f, Canvas& cv) override {
    const Scene& s = f.scene;
    const Scenario& sc = s.run.scenario;
    const std::vector<Vec3>& p = f.p;
    FrameStats& st = cv.stats;
    // Dense graphs (edges a few pixels long) fade so that the bodies stay visible.
    const float fade = static_cast<float>(std::clamp(typical_edge_m(sc) * s.px_per_m() / 24, 0.3, 1.0));
    const Colour measured{0.30f, 0.35f, 0.45f, 0.75f * fade}, hidden{0.45f, 0.48f, 0.55f, 0.55f * fade},
        switched{0.58f, 0.40f, 0.74f, 0.85f * fade};
    const float wide = sc.n() > 200 ? 1.0f : 1.5f;
    if (!f.extras.has_sensing) {
      for (const Edge& e : sc.edges) cv.line(p[e.i], p[e.j], measured, measured);
      st.measured_edges = static_cast<int>(sc.edges.size());
      cv.flush(GL_LINES, cv.lines, wide);
      return;
    }
    if (!replay_) replay_.emplace(&f.extras.sensing);
    std::map<std::pair<int, int>, bool> seen;  // undirected pair -> measured in some direction
    for (const EdgeStatus& es : replay_->at(f.t)) {
      const auto key = std::minmax(es.robot, es.neighbour);
      bool& v = seen[{key.first, key.second}];
      v = v || es.visible;
    }
    std::vector<std::pair<int, int>> graph;
    for (const Edge& e : sc.edges) {
      const auto key = std::minmax(e.i, e.j);
      graph.emplace_back(key.first, key.second);
      const auto it = seen.find({key.first, key.second});
      if (it != seen.end() && it->second) {
        cv.line(p[e.i], p[e.j], measured, measured);
        ++st.measured_edges;
      }
    }
    cv.flush(GL_LINES, cv.lines, wide);
    std::sort(graph.begin(), graph.end());
    for (const auto& [ij, vis] : seen) {
      if (vis && !std::binary_search(graph.begin(), graph.end(), ij)) {
        cv.line(p[ij.first], p[ij.second], switched, switched);
        ++st.switched_edges;
      }
    }
    cv.flush(GL_LINES, cv.lines, wide);
    for (const Edge& e : sc.edges) {
      const auto key = std::minmax(e.i, e.j);
      const auto it = seen.find({key.first, key.second});
      if (it == seen.end() || !it->second) {
        cv.dashed(p[e.i], p[e.j], hidden);
        ++st.hidden_edges;
      }
    }
    cv.flush(GL_LINES, cv.lines, 1.0f);
  }

 private:
  // [m] median length of the graph's edges in the target formation (0 without edges).
  double typical_edge_m(const Scenario& sc) {
    if (edge_m_ >= 0) return edge_m_;
    std::vector<double> len;
    for (const Edge& e : sc.edges) len.push_back((sc.robots[e.i].target_W - sc.robots[e.j].target_W).norm());
    edge_m_ = 0;
    if (!len.empty()) {
      std::nth_element(len.begin(), len.begin() + static_cast<std::ptrdiff_t>(len.size() / 2), len.end());
      edge_m_ = len[len.size() / 2];
    }
    return edge_m_;
  }

  double edge_m_ = -1;
  std::optional<SensingReplay> replay_;  // the measured edges at t, from sensing.csv
};

}  // namespace

std::unique_ptr<Layer> graph_edges_layer() { return std::make_unique<GraphEdges>(); }

}  // namespace bfsim::render
