#include "render/text.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace bfsim::render {

namespace {

const char* font_path() {
  if (const char* env = std::getenv("BFSIM_FONT")) return env;
  return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
}

}  // namespace

Font::Font(const std::vector<unsigned char>& ttf, float pixel_height) {
  for (kSize = 512; kSize <= 4096; kSize *= 2) {
    atlas_.assign(static_cast<std::size_t>(kSize) * kSize, 0);
    if (stbtt_BakeFontBitmap(ttf.data(), 0, pixel_height, atlas_.data(), kSize, kSize, 32, 95,
                             chars_.data()) > 0) {
      height_ = pixel_height;
      return;
    }
  }
  throw std::runtime_error("the font does not fit the glyph atlas");
}

float Font::width(const std::string& s) const {
  float x = 0, y = 0;
  for (unsigned char c : s) {
    if (c < 32 || c > 126) continue;
    stbtt_aligned_quad q;
    stbtt_GetBakedQuad(chars_.data(), kSize, kSize, c - 32, &x, &y, &q, 1);
  }
  return x;
}

void Font::draw(std::vector<std::uint8_t>& img, int w, int h, float x, float y, const std::string& s,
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

std::vector<unsigned char> read_font() {
  std::ifstream in(font_path(), std::ios::binary);
  if (!in) {
    throw std::runtime_error(std::string("font ") + font_path() +
                             " not found: install fonts-dejavu-core (or set BFSIM_FONT)");
  }
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void fill_rect(std::vector<std::uint8_t>& img, int w, int h, int x0, int y0, int x1, int y1,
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

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace bfsim::render
