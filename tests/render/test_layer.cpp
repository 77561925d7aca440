// The renderer's layers (src/render/layer.hpp): their order, and each drawing only in its views.
#include <catch2/catch.hpp>

#include "bfsim/scenario/scenario.hpp"
#include "render/canvas.hpp"
#include "render/layer.hpp"
#include "support.hpp"

using namespace bfsim;

TEST_CASE("regression: the layers are drawn in the order of the single-file renderer", "[renderer]") {
  std::vector<std::string> names;
  for (const auto& l : render::make_layers()) names.push_back(l->name());
  // Ghosts and gamma rings under the bodies in top views, translucent over them in 3-D.
  const std::vector<std::string> want{"grid",          "obstacles",     "trails",
                                      "fov_wedges",    "graph_edges",
                                      "drop_lines",    "ghosts (top views)",
                                      "gamma_rings (top views)", "bodies",
                                      "gamma_rings (3-D)",       "ghosts (3-D)",
                                      "contact_markers"};
  CHECK(names == want);
}

TEST_CASE("a layer of one kind of view draws nothing in the other", "[renderer]") {
  RecordedRun run;
  run.scenario = load_scenario(test::source_path("scenarios/paper_square.yaml"), {});
  RenderOptions opt;
  opt.width = 640;
  opt.height = 360;  // bodies 7.8 px across: meshes with rims, not dots
  opt.gl = Renderer::providers().front();
  const render::Scene s(run, opt);
  const render::RunExtras extras;
  render::Canvas cv(opt);
  render::Frame f(s, extras);
  for (const RobotSpec& r : run.scenario.robots) f.p.push_back(r.start_W);
  f.colours.assign(f.p.size(), render::colour(follower_colour()));
  auto calls = [&](std::unique_ptr<render::Layer> l) {
    cv.begin(s.camera(0), s.planar, true);
    l->draw(f, cv);
    return cv.stats.draw_calls;
  };
  REQUIRE(s.planar);
  CHECK(calls(render::drop_lines_layer()) == 0);
  CHECK(calls(render::ghosts_layer(false)) == 0);
  // The two followers' ghosts: one batch of discs and one of their rims.
  CHECK(calls(render::ghosts_layer(true)) == 2);
  // The four bodies, all discs: the same two draw calls.
  CHECK(calls(render::bodies_layer()) == 2);
  CHECK(calls(render::obstacles_layer()) == 0);  // the paper square has none
}

TEST_CASE("the obstacles layer fills each pillar and arena wall in top views", "[renderer][obstacles]") {
  RecordedRun run;
  run.scenario = load_scenario(test::source_path("scenarios/arena.yaml"), {});
  RenderOptions opt;
  opt.width = 640;
  opt.height = 360;
  opt.gl = Renderer::providers().front();
  const render::Scene s(run, opt);
  const render::RunExtras extras;
  render::Canvas cv(opt);
  render::Frame f(s, extras);
  for (const RobotSpec& r : run.scenario.robots) f.p.push_back(r.start_W);
  f.colours.assign(f.p.size(), render::colour(follower_colour()));
  REQUIRE(s.planar);
  cv.begin(s.camera(0), s.planar, true);
  render::obstacles_layer()->draw(f, cv);
  CHECK(cv.stats.draw_calls == 2);  // the fills, the rims
  // Three pillars as 32-gons (30 triangles, 32 rim segments each), four walls (2 and 4).
  CHECK(cv.stats.triangles == 3 * 30 + 4 * 2);
  CHECK(cv.stats.line_vertices == 2 * (3 * 32 + 4 * 4));
}
