// Off-screen renderer: draws a recorded run (never the live simulation) with OpenGL through
// OSMesa or EGL, no display or GPU needed. GL types stay inside src/.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bfsim/io/run_folder.hpp"
#include "bfsim/spec/scenario.hpp"

namespace bfsim {

struct RenderOptions {
  int width = 1280;
  int height = 720;
  std::string gl = "osmesa";     // osmesa | egl
  std::string view = "auto";     // auto | top | three-quarter | orbit
  double trail_seconds = 0;      // 0: a fifth of the run
  double zoom = 1.0;             // > 1 zooms in
};

class Renderer {
 public:
  Renderer(const RecordedRun& run, const RenderOptions& opt);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws the scene at time t: RGB24, rows top to bottom, width * height * 3 bytes.
  const std::vector<std::uint8_t>& draw(double t);
  // Pixel (column, row from the top) where a world point appears at time t.
  std::optional<std::pair<int, int>> project(const Vec3& p_W, double t) const;
  std::string provider() const;
  bool multisampled() const;

  static std::vector<std::string> providers();  // compiled in, preferred first

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Colours (sRGB 0-255) used for leaders and followers, exposed for tests.
struct Rgb {
  std::uint8_t r, g, b;
};
Rgb leader_colour();
Rgb follower_colour();

}  // namespace bfsim
