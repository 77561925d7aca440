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

namespace {

// A shipped scenario's first frame in a 640 x 360 view (bodies 7.8 px across for the paper
// square: meshes with rims, not dots), robots at their starts; draw() counts one layer's work.
struct FirstFrame {
  explicit FirstFrame(const std::string& scenario) : run(loaded(scenario)), s(run, options()), cv(options()), f(s, extras) {
    for (const RobotSpec& r : run.scenario.robots) f.p.push_back(r.start_W);
    f.colours.assign(f.p.size(), render::colour(follower_colour()));
  }
  static RecordedRun loaded(const std::string& scenario) {
    RecordedRun r;
    r.scenario = load_scenario(test::source_path("scenarios/" + scenario), {});
    return r;
  }
  static RenderOptions options() {
    RenderOptions opt;
    opt.width = 640;
    opt.height = 360;
    opt.gl = Renderer::providers().front();
    return opt;
  }
  const FrameStats& draw(std::unique_ptr<render::Layer> l) {
    cv.begin(s.camera(0), s.planar, true);
    l->draw(f, cv);
    return cv.stats;
  }
  RecordedRun run;
  const render::Scene s;
  const render::RunExtras extras;
  render::Canvas cv;
  render::Frame f;
};

}  // namespace

TEST_CASE("a layer of one kind of view draws nothing in the other", "[renderer]") {
  FirstFrame ff("paper_square.yaml");
  auto calls = [&](std::unique_ptr<render::Layer> l) { return ff.draw(std::move(l)).draw_calls; };
  REQUIRE(ff.s.planar);
  CHECK(calls(render::drop_lines_layer()) == 0);
  CHECK(calls(render::ghosts_layer(false)) == 0);
  // The two followers' ghosts: one batch of discs and one of their rims.
  CHECK(calls(render::ghosts_layer(true)) == 2);
  // The four bodies, all discs: the same two draw calls.
  CHECK(calls(render::bodies_layer()) == 2);
  CHECK(calls(render::obstacles_layer()) == 0);  // the paper square has none
}

TEST_CASE("the obstacles layer fills each pillar and arena wall in top views", "[renderer][obstacles]") {
  FirstFrame ff("arena.yaml");
  REQUIRE(ff.s.planar);
  const FrameStats& st = ff.draw(render::obstacles_layer());
  CHECK(st.draw_calls == 2);  // the fills, the rims
  // Three pillars as 32-gons (30 triangles, 32 rim segments each), four walls (2 and 4).
  CHECK(st.triangles == 3 * 30 + 4 * 2);
  CHECK(st.line_vertices == 2 * (3 * 32 + 4 * 4));
}
