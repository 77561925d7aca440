// graph: complete, or a list of edges between named robots.
#include "read_sections.hpp"

#include "bfsim/scenario/limits.hpp"
#include <algorithm>
#include <unordered_map>

namespace bfsim::scenario_read {

void read_graph(const Context& ctx, const YNode& n, Scenario& sc) {
  if (n.is_scalar()) {
    ctx.note(n, "graph");
    if (n.str() != "complete") {
      ctx.fail(n, "graph", "expected 'complete' or {edges: [[A, B], ...]}, got " + quoted(n.str()));
    }
    sc.complete_graph = true;
    const std::size_t nr = sc.robots.size();
    // n(n-1)/2 refused before it is allocated (nr <= kMaxRobots: no overflow).
    const std::size_t count = nr * (nr - std::min<std::size_t>(nr, 1)) / 2;
    if (count > limits::kMaxEdges) {
      ctx.fail(n, "graph",
               "complete with " + std::to_string(nr) + " robots is " + std::to_string(count) +
                   " edges, more than the limit of " + std::to_string(limits::kMaxEdges) +
                   "; list the edges instead");
    }
    sc.edges.reserve(count);
    for (int i = 0; i < sc.n(); ++i) {
      for (int j = i + 1; j < sc.n(); ++j) sc.edges.push_back({i, j});
    }
    return;
  }
  const MapReader m(ctx, n, "graph", {"edges"});
  const YNode edges = m.required("edges");
  ctx.note(edges, "graph.edges");
  if (!edges.is_sequence()) {
    ctx.fail(edges, "graph.edges", std::string("expected a list of [A, B] pairs, got ") +
                                       kind_name(edges));
  }
  check_length(ctx, edges, "graph.edges", limits::kMaxEdges, "edges");
  std::unordered_map<std::string, int> by_name;  // edges of large teams: no O(n) lookups
  for (int k = 0; k < sc.n(); ++k) by_name.emplace(sc.robots[k].name, k);
  // An end's path ("graph.edges[k][0]") is spelled only for its error: 600 000 strings too long
  // to be stored in place at 100 000 robots.
  auto index_of = [&](const YNode& e, const std::string& edge_path, int end) {
    const auto path = [&] { return edge_path + (end == 0 ? "[0]" : "[1]"); };
    if (!e.is_scalar()) (void)as_string(ctx, e, path());  // fails
    const std::string nm = e.str();
    const auto it = by_name.find(nm);
    if (it == by_name.end()) ctx.fail(e, path(), "unknown robot " + quoted(nm));
    return it->second;
  };
  sc.edges.reserve(edges.size());
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const std::string path = "graph.edges[" + std::to_string(k) + "]";
    const YNode e = edges[k];
    ctx.note(e, path);
    if (!e.is_sequence() || e.size() != 2) {
      ctx.fail(e, path, "an edge is a pair of robot names [A, B]");
    }
    const int i = index_of(e[0], path, 0);
    const int j = index_of(e[1], path, 1);
    sc.edges.push_back({i, j});
  }
}

}  // namespace bfsim::scenario_read
