// Off-screen renderer: check the picture itself, for every GL provider built in.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <set>

#include "bfsim/io/recorder.hpp"
#include "bfsim/render/renderer.hpp"
#include "bfsim/sim/simulate.hpp"
#include "support.hpp"

using namespace bfsim;

namespace {

// A short recorded paper run in a temp folder.
std::filesystem::path record_paper(const test::TempDir& dir, const std::vector<Override>& sets) {
  const Model m = make_model(load_scenario(test::source_path("scenarios/paper_square.yaml"), sets));
  const auto out = dir.path() / m.scenario.name;
  Recorder rec(m, out);
  RunControl ctl;
  ctl.on_tick = [&rec](const Model& mm, const State& s) { rec.on_tick(mm, s); };
  rec.finish(m, simulate(m, ctl));
  return out;
}

Rgb pixel(const std::vector<std::uint8_t>& img, int w, int col, int row) {
  const std::uint8_t* p = &img[(static_cast<std::size_t>(row) * w + col) * 3];
  return {p[0], p[1], p[2]};
}

int distance(Rgb a, Rgb b) { return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b); }

}  // namespace

TEST_CASE("a rendered frame shows the robots where they are, and the overlay", "[renderer]") {
  test::TempDir dir;
  const RecordedRun run = load_run(record_paper(dir, {{"duration=2"}}));
  REQUIRE(!Renderer::providers().empty());
  for (const std::string& gl : Renderer::providers()) {
    INFO("provider " << gl);
    RenderOptions opt;
    opt.width = 480;
    opt.height = 270;
    opt.gl = gl;
    Renderer r(run, opt);
    CHECK(r.provider() == gl);
    const double t = 1.0;
    const auto& img = r.draw(t);
    REQUIRE(img.size() == 480u * 270u * 3u);
    // Not blank: many colours, and not all background.
    std::set<int> colours;
    for (std::size_t k = 0; k < img.size(); k += 3) colours.insert(img[k] << 16 | img[k + 1] << 8 | img[k + 2]);
    CHECK(colours.size() > 50);
    // Each robot's colour at its projected centre.
    const auto p = run.positions_at(t);
    for (int i = 0; i < run.scenario.n(); ++i) {
      const auto px = r.project(p[i], t);
      REQUIRE(px);
      const Rgb want = run.scenario.robots[i].role == Role::leader ? leader_colour() : follower_colour();
      INFO("robot " << run.scenario.robots[i].name << " at " << px->first << "," << px->second);
      CHECK(distance(pixel(img, 480, px->first, px->second), want) < 30);
    }
    // The projection is not trivially constant: L1 and L2 land 4 m apart on screen.
    CHECK(r.project(p[1], t)->first - r.project(p[0], t)->first > 100);
    // The heads-up overlay: dark text pixels inside the white box at the top left.
    int dark = 0;
    for (int row = 12; row < 80; ++row)
      for (int col = 12; col < 200; ++col) dark += pixel(img, 480, col, row).r < 90;
    CHECK(dark > 150);
    // The scene changes with time.
    const auto first = img;
    CHECK(r.draw(0.0) != first);
  }
}

TEST_CASE("the 3-D view frames every robot", "[renderer]") {
  test::TempDir dir;
  const Model m = make_model(load_scenario(test::source_path("scenarios/tetra_3d.yaml"), {{"duration=1"}}));
  Recorder rec(m, dir.path() / "t");
  RunControl ctl;
  ctl.on_tick = [&rec](const Model& mm, const State& s) { rec.on_tick(mm, s); };
  rec.finish(m, simulate(m, ctl));
  const RecordedRun run = load_run(dir.path() / "t");
  RenderOptions opt;
  opt.width = 320;
  opt.height = 240;
  opt.gl = Renderer::providers().front();
  Renderer r(run, opt);
  const auto& img = r.draw(0.5);
  const auto p = run.positions_at(0.5);
  for (int i = 0; i < run.scenario.n(); ++i) {
    const auto px = r.project(p[i], 0.5);
    REQUIRE(px);  // inside the frame
    const Rgb got = pixel(img, 320, px->first, px->second);
    const Rgb want = run.scenario.robots[i].role == Role::leader ? leader_colour() : follower_colour();
    // Shaded spheres: same hue family, darker or lighter.
    INFO("robot " << i);
    CHECK(distance(got, {255, 255, 255}) > 60);
    CHECK((want.b > want.r) == (got.b > got.r));
  }
}
