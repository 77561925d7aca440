// Text for the heads-up display, drawn on the CPU into the read-back RGB image: DejaVu Sans
// baked once per size into a glyph atlas and blitted from it, and filled translucent boxes.
#pragma once

#include <stb/stb_truetype.h>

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

// The TrueType file of $BFSIM_FONT, else DejaVu Sans (std::runtime_error naming the package).
std::vector<unsigned char> read_font();

// Blends colour c with opacity alpha/255 over the pixels [x0, x1) x [y0, y1), clipped.
void fill_rect(std::vector<std::uint8_t>& img, int w, int h, int x0, int y0, int x1, int y1,
               Rgb c, int alpha);

// printf of one number.
std::string fmt(const char* f, double v);

}  // namespace bfsim::render
