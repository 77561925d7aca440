#include "bfsim/render/video.hpp"

#include <spawn.h>
#include <stb/stb_image_write.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace bfsim {

namespace fs = std::filesystem;

int frame_count(double sim_seconds, double speed, int fps) {
  return static_cast<int>(std::floor(sim_seconds / speed * fps + 1e-9)) + 1;
}

double effective_speed(const RecordedRun& run, const VideoOptions& opt) {
  if (opt.speed > 0) return opt.speed;
  return std::max(run.end_time() / 15.0, 1e-3);
}

namespace {

// The ffmpeg program reading raw RGB frames on its standard input; started with an argument
// vector (no shell).
class Encoder {
 public:
  Encoder(const VideoOptions& opt, int w, int h, const fs::path& out) {
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    std::vector<std::string> args{opt.ffmpeg, "-nostdin", "-y", "-loglevel", "error", "-f", "rawvideo",
                                  "-pix_fmt", "rgb24", "-s", size, "-r", std::to_string(opt.fps),
                                  "-i", "pipe:0", "-c:v", "libx264", "-preset", opt.preset, "-crf", "20",
                                  "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4",
                                  out.string()};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("cannot create a pipe to ffmpeg");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[0], 0);
    posix_spawn_file_actions_addclose(&fa, fds[1]);
    const int rc = posix_spawnp(&pid_, opt.ffmpeg.c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    close(fds[0]);
    if (rc != 0) {
      close(fds[1]);
      throw std::runtime_error("cannot start '" + opt.ffmpeg + "' (" + std::strerror(rc) +
                               "): install the Debian package ffmpeg");
    }
    fd_ = fds[1];
  }
  ~Encoder() {
    if (fd_ >= 0) finish();
  }
  void write(const std::vector<std::uint8_t>& frame) {
    std::size_t off = 0;
    while (off < frame.size()) {
      const ssize_t n = ::write(fd_, frame.data() + off, frame.size() - off);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw std::runtime_error("ffmpeg stopped reading frames (see its message above)");
      off += static_cast<std::size_t>(n);
    }
  }
  // Closes the stream and waits; true when ffmpeg exited 0.
  bool finish() {
    close(fd_);
    fd_ = -1;
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
};

}  // namespace

VideoResult render_video(const RecordedRun& run, const VideoOptions& opt, const fs::path& dir,
                         const std::function<void(int, int)>& progress,
                         const std::atomic<bool>* stop) {
  std::signal(SIGPIPE, SIG_IGN);  // a dead ffmpeg is an error to report, not a signal to die of
  const auto t0 = std::chrono::steady_clock::now();
  fs::create_directories(dir);
  Renderer renderer(run, opt.render);
  const double speed = effective_speed(run, opt);
  const int total = frame_count(run.end_time(), speed, opt.fps);
  VideoResult res;
  auto frame_time = [&](int k) { return std::min(k * speed / opt.fps, run.end_time()); };
  if (opt.frames) {
    res.output = dir / "frames";
    fs::create_directories(res.output);
    for (int k = 0; k < total; ++k) {
      if (stop && stop->load()) {
        res.interrupted = true;
        break;
      }
      const auto& img = renderer.draw(frame_time(k));
      char name[32];
      std::snprintf(name, sizeof name, "frame_%06d.png", k);
      const fs::path tmp = res.output / (std::string(name) + ".tmp");
      if (!stbi_write_png(tmp.c_str(), opt.render.width, opt.render.height, 3, img.data(), opt.render.width * 3)) {
        throw std::runtime_error("cannot write " + tmp.string());
      }
      fs::rename(tmp, res.output / name);
      ++res.frames;
      if (progress) progress(res.frames, total);
    }
  } else {
    res.output = dir / "video.mp4";
    const fs::path partial = dir / "video.mp4.partial";
    {
      Encoder enc(opt, opt.render.width, opt.render.height, partial);
      try {
        for (int k = 0; k < total; ++k) {
          if (stop && stop->load()) {
            res.interrupted = true;
            break;
          }
          enc.write(renderer.draw(frame_time(k)));
          ++res.frames;
          if (progress) progress(res.frames, total);
        }
      } catch (...) {
        enc.finish();
        std::error_code ec;
        fs::remove(partial, ec);
        throw;
      }
      if (!enc.finish()) {
        std::error_code ec;
        fs::remove(partial, ec);
        throw std::runtime_error("ffmpeg failed to encode " + res.output.string());
      }
    }
    fs::rename(partial, res.output);  // frames so far: a complete, playable file
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace bfsim
