// Benchmark: video throughput of `bfsim render` at 1280x720, measured side by side in one run on
// the paper's scenario and on generated lattices of 1 000 and 10 000 robots: render only (draw +
// readback + overlay) and end to end (frames streamed to ffmpeg, H.264), best of two repetitions.
// Usage: build/bench_render [--frames N] [--gl osmesa|egl] [--cases paper,1000,10000] [--smoke]
// --smoke (CI): 320x180, a few frames, a 100-robot lattice; checks that it runs, times nothing.
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bfsim/app/generate.hpp"
#include "bfsim/io/recorder.hpp"
#include "bfsim/render/renderer.hpp"
#include "bfsim/render/video.hpp"
#include "bfsim/sim/simulate.hpp"
#include "bench_team.hpp"

using namespace bfsim;
namespace fs = std::filesystem;

namespace {

struct Case {
  std::string name;
  int robots;       // 0: the paper's scenario
  double duration;  // [s] simulated
  int frames;
};

// [s] CPU time of this process and of its waited-for children (ffmpeg), all threads.
double cpu_seconds() {
  double s = 0;
  for (int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
    rusage u{};
    getrusage(who, &u);
    s += static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  }
  return s;
}

struct Result {
  double render_fps = 0, video_fps = 0;
  double video_cpu_ms = 1e300;  // [ms] CPU per frame, end to end (bfsim + ffmpeg)
  int draw_calls = 0, frames = 0;
};

fs::path record(const Case& c, const fs::path& dir) {
  const int every = c.robots >= 5000 ? 10 : 5;
  Scenario sc = c.robots == 0 ? bench::team(0, 2, 3)
                              : bench::team(c.robots, 2, 3,
                                            {{"duration=" + std::to_string(c.duration)},
                                             {"record.every=" + std::to_string(every)}});
  const Model m = make_model(std::move(sc));
  const fs::path out = dir / c.name;
  Recorder rec(m, out);
  RunControl ctl;
  ctl.on_tick = [&rec](const Model& mm, const State& s) { rec.on_tick(mm, s); };
  rec.finish(m, simulate(m, ctl));
  return out;
}

Result measure(const RecordedRun& run, VideoOptions vo, int frames, const fs::path& dir) {
  vo.speed = run.end_time() * vo.fps / (frames - 1);  // exactly `frames` frames
  Result res;
  for (int rep = 0; rep < 2; ++rep) {  // alternate, keep the faster of each
    {
      Renderer r(run, vo.render);
      const auto t0 = std::chrono::steady_clock::now();
      std::size_t sum = 0;
      for (int k = 0; k < frames; ++k) sum += r.draw(k * vo.speed / vo.fps)[static_cast<std::size_t>(k % 100)];
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      res.render_fps = std::max(res.render_fps, frames / s);
      res.draw_calls = r.stats().draw_calls;
      if (sum == 42) std::puts("");  // keep the work observable
    }
    {
      const double c0 = cpu_seconds();
      const VideoResult v = render_video(run, vo, dir / "video");
      res.video_cpu_ms = std::min(res.video_cpu_ms, 1e3 * (cpu_seconds() - c0) / v.frames);
      res.video_fps = std::max(res.video_fps, v.frames / v.seconds);
      res.frames = v.frames;
      fs::remove_all(dir / "video");
    }
  }
  return res;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 0, width = 1280, height = 720;
  bool smoke = false;
  std::string gl = Renderer::providers().front(), which = "paper,1000,10000";
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--frames") && k + 1 < argc) frames = std::atoi(argv[++k]);
    if (!std::strcmp(argv[k], "--gl") && k + 1 < argc) gl = argv[++k];
    if (!std::strcmp(argv[k], "--cases") && k + 1 < argc) which = argv[++k];
    if (!std::strcmp(argv[k], "--smoke")) smoke = true;
  }
  std::vector<Case> cases;
  if (smoke) {
    width = 320, height = 180;
    cases = {{"paper", 0, 60, 6}, {"100", 100, 0.2, 4}};
  } else {
    std::stringstream in(which);
    std::string name;
    while (std::getline(in, name, ',')) {
      if (name == "paper") cases.push_back({"paper", 0, 60, 300});
      else cases.push_back({name, std::atoi(name.c_str()), 2.0, std::atoi(name.c_str()) >= 5000 ? 60 : 150});
    }
  }
  const fs::path dir = fs::temp_directory_path() / ("bfsim-bench-render-" + std::to_string(getpid()));
  VideoOptions vo;
  vo.render.width = width;
  vo.render.height = height;
  vo.render.gl = gl;
  vo.fps = 30;
  std::printf("bench_render: %dx%d, %s, H.264 %s, LP_NUM_THREADS=%s\n", width, height, gl.c_str(), vo.preset.c_str(),
              std::getenv("LP_NUM_THREADS") ? std::getenv("LP_NUM_THREADS") : "(llvmpipe default)");
  std::printf("  %-8s %7s %7s %12s %14s %13s %6s\n", "case", "robots", "frames", "render fps", "end-to-end fps",
              "CPU ms/frame", "draws");
  std::map<std::string, Result> got;
  for (const Case& c : cases) {
    const RecordedRun run = load_run(record(c, dir));
    const int n = frames > 0 && !smoke ? frames : c.frames;
    const Result r = measure(run, vo, n, dir);
    got[c.name] = r;
    std::printf("  %-8s %7d %7d %12.1f %14.1f %13.1f %6d\n", c.name.c_str(), run.scenario.n(), r.frames, r.render_fps,
                r.video_fps, r.video_cpu_ms, r.draw_calls);
    std::fflush(stdout);
  }
  if (got.count("paper") && got.count("1000")) {
    std::printf("  ratio 1000 / paper (end to end): %.2f\n", got["1000"].video_fps / got["paper"].video_fps);
  }
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) > 0) std::printf("  load average %.2f (cores %ld)\n", load[0], sysconf(_SC_NPROCESSORS_ONLN));
  fs::remove_all(dir);
  return 0;
}
