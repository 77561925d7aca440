// Videos and frame sequences of recorded runs: the renderer's frames streamed to the ffmpeg
// program (H.264, yuv420p, plays in a browser) or written as numbered PNGs.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>

#include "bfsim/render/renderer.hpp"

namespace bfsim {

struct VideoOptions {
  RenderOptions render;
  int fps = 30;
  double speed = 0;     // simulated seconds per video second; 0: the run lasts about 15 s
  bool frames = false;  // numbered PNGs instead of video.mp4
  std::string ffmpeg = "ffmpeg";
  std::string preset = "veryfast";  // x264 preset
};

// One frame every 1/fps video seconds, both end points included.
int frame_count(double sim_seconds, double speed, int fps);
double effective_speed(const RecordedRun& run, const VideoOptions& opt);

struct VideoResult {
  int frames = 0;
  double seconds = 0;            // wall time
  std::filesystem::path output;  // video.mp4 or the frames/ folder
  bool interrupted = false;
};

// Writes DIR/video.mp4 (or DIR/frames/frame_NNNNNN.png). `progress(done, total)` after each
// frame. Throws std::runtime_error (missing ffmpeg, GL failure) with a one-line reason.
VideoResult render_video(const RecordedRun& run, const VideoOptions& opt,
                         const std::filesystem::path& dir,
                         const std::function<void(int, int)>& progress = {},
                         const std::atomic<bool>* stop = nullptr);

}  // namespace bfsim
