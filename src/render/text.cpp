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

std::vector<unsigned char> read_font() {
  std::ifstream in(font_path(), std::ios::binary);
  if (!in) {
    throw std::runtime_error(std::string("font ") + font_path() +
                             " not found: install fonts-dejavu-core (or set BFSIM_FONT)");
  }
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace bfsim::render
