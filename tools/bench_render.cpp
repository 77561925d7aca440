// Benchmark: video throughput of `bfsim render` at 1280x720, measured side by side in one run:
// render only (draw + readback + overlay) and render + encode (frames streamed to ffmpeg).
// Usage: build/bench_render [--frames N] [--gl osmesa|egl] [--smoke]
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "bfsim/io/recorder.hpp"
#include "bfsim/render/renderer.hpp"
#include "bfsim/sim/simulate.hpp"
#include "bfsim/render/video.hpp"

using namespace bfsim;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  int frames = 300, width = 1280, height = 720;
  std::string gl = Renderer::providers().front();
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--frames") && k + 1 < argc) frames = std::atoi(argv[++k]);
    if (!std::strcmp(argv[k], "--gl") && k + 1 < argc) gl = argv[++k];
    if (!std::strcmp(argv[k], "--smoke")) frames = 10, width = 320, height = 180;
  }
  const fs::path dir = fs::temp_directory_path() / ("bfsim-bench-render-" + std::to_string(getpid()));
  const Model m = make_model(load_scenario(BFSIM_SOURCE_DIR "/scenarios/paper_square.yaml"));
  {
    Recorder rec(m, dir);
    RunControl ctl;
    ctl.on_tick = [&rec](const Model& mm, const State& s) { rec.on_tick(mm, s); };
    rec.finish(m, simulate(m, ctl));
  }
  const RecordedRun run = load_run(dir);
  VideoOptions vo;
  vo.render.width = width;
  vo.render.height = height;
  vo.render.gl = gl;
  vo.speed = run.end_time() * 30 / (frames - 1);  // exactly `frames` frames
  vo.fps = 30;

  bool msaa = false;
  double render_s = 0, video_s = 0;
  int video_frames = 0;
  for (int rep = 0; rep < 2; ++rep) {  // alternate, keep the faster of each
    {
      Renderer r(run, vo.render);
      msaa = r.multisampled();
      const auto t0 = std::chrono::steady_clock::now();
      std::size_t sum = 0;
      for (int k = 0; k < frames; ++k) sum += r.draw(k * vo.speed / vo.fps)[k % 100];
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      render_s = rep == 0 ? s : std::min(render_s, s);
      if (sum == 42) std::puts("");  // keep the work observable
    }
    {
      const VideoResult v = render_video(run, vo, dir / "video");
      video_s = rep == 0 ? v.seconds : std::min(video_s, v.seconds);
      video_frames = v.frames;
    }
  }
  std::printf("bench_render: %dx%d, %s%s, %d frames, LP_NUM_THREADS=%s\n", width, height, gl.c_str(),
              msaa ? " (4x MSAA)" : "", frames,
              std::getenv("LP_NUM_THREADS") ? std::getenv("LP_NUM_THREADS") : "(llvmpipe default)");
  std::printf("  render only      %8.1f fps\n", frames / render_s);
  std::printf("  render + encode  %8.1f fps  (%d frames, H.264 veryfast)\n", video_frames / video_s, video_frames);
  std::printf("  ratio            %8.2f  (render+encode / render only)\n", (video_frames / video_s) / (frames / render_s));
  fs::remove_all(dir);
  return 0;
}
