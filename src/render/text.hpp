// Text for the heads-up display, drawn on the CPU into the read-back RGB image: DejaVu Sans
// baked once per size into a glyph atlas and blitted from it, and filled translucent boxes.
#pragma once

#include <stb/stb_truetype.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "bfsim/render/renderer.hpp"

namespace bfsim::render {

// ASCII 32..126 baked once at one pixel height into an alpha atlas; text is blitted from it.
class Font {
 public:
  // The atlas grows (512, 1024, ... 4096 px square) until the glyphs fit: --height 4320 draws
  // 120 px text. Sizes that fit in 512 px bake exactly as before.
  Font(const std::vector<unsigned char>& ttf, float pixel_height);
  float height() const { return height_; }
  float width(const std::string& s) const;
  // Alpha-blends text with its baseline at (x, y) into an RGB image.
  void draw(std::vector<std::uint8_t>& img, int w, int h, float x, float y, const std::string& s,
            Rgb col) const;

 private:
  int kSize = 512;  // atlas side [px]
  std::vector<unsigned char> atlas_;
  std::array<stbtt_bakedchar, 95> chars_{};
  float height_ = 0;
};

// ---- inline definitions ----

inline void Font::draw(std::vector<std::uint8_t>& img, int w, int h, float x, float y, const std::string& s,
                       Rgb col) const {
  for (unsigned char c : s) {
    if (c < 32 || c > 126) continue;
    stbtt_aligned_quad q;
    stbtt_GetBakedQuad(chars_.data(), kSize, kSize, c - 32, &x, &y, &q, 1);
    const int x0 = static_cast<int>(q.x0), y0 = static_cast<int>(q.y0);
    const int gw = static_cast<int>(q.x1 - q.x0), gh = static_cast<int>(q.y1 - q.y0);
    const int u0 = static_cast<int>(q.s0 * static_cast<float>(kSize) + 0.5f),
              v0 = static_cast<int>(q.t0 * static_cast<float>(kSize) + 0.5f);
    for (int r = 0; r < gh; ++r) {
      const int py = y0 + r;
      if (py < 0 || py >= h) continue;
      for (int k = 0; k < gw; ++k) {
        const int px = x0 + k;
        if (px < 0 || px >= w) continue;
        const int a = atlas_[(v0 + r) * kSize + u0 + k];
        if (a == 0) continue;
        std::uint8_t* p = &img[(static_cast<std::size_t>(py) * w + px) * 3];
        p[0] = static_cast<std::uint8_t>((col.r * a + p[0] * (255 - a)) / 255);
        p[1] = static_cast<std::uint8_t>((col.g * a + p[1] * (255 - a)) / 255);
        p[2] = static_cast<std::uint8_t>((col.b * a + p[2] * (255 - a)) / 255);
      }
    }
  }
}

// The TrueType file of $BFSIM_FONT, else DejaVu Sans (std::runtime_error naming the package).
std::vector<unsigned char> read_font();

// Blends colour c with opacity alpha/255 over the pixels [x0, x1) x [y0, y1), clipped. Inline,
// like Font::draw: the heads-up display calls it with constant colours and opacities.
inline void fill_rect(std::vector<std::uint8_t>& img, int w, int h, int x0, int y0, int x1, int y1,
                      Rgb c, int alpha) {
  for (int y = std::max(0, y0); y < std::min(h, y1); ++y) {
    for (int x = std::max(0, x0); x < std::min(w, x1); ++x) {
      std::uint8_t* p = &img[(static_cast<std::size_t>(y) * w + x) * 3];
      p[0] = static_cast<std::uint8_t>((c.r * alpha + p[0] * (255 - alpha)) / 255);
      p[1] = static_cast<std::uint8_t>((c.g * alpha + p[1] * (255 - alpha)) / 255);
      p[2] = static_cast<std::uint8_t>((c.b * alpha + p[2] * (255 - alpha)) / 255);
    }
  }
}

// printf of one number.
std::string fmt(const char* f, double v);

}  // namespace bfsim::render
