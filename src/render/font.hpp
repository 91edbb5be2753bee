// A built-in 5x7 pixel bitmap font for labels and legends drawn into an Image (no font library).
//
// Covers printable ASCII (32..126); any other byte draws as '?'. Each glyph advances 6 units (5 columns
// and one of spacing) and is 7 units tall; `scale` multiplies units into pixels (scale 2 = 12x14 px).
#pragma once

#include <string_view>

#include "render/image.hpp"

namespace orthoset {

struct TextStyle {
  int scale = 2;  ///< pixels per font unit (>= 1)
  Color color = {20, 20, 20, 255};
};

/// Width and height in pixels of `text` on one line (no trailing spacing column).
int text_width(std::string_view text, const TextStyle& style = {});
int text_height(const TextStyle& style = {});

/// Draws `text` with its top-left corner at (x, y); clipped to the image.
void draw_text(Image& image, int x, int y, std::string_view text, const TextStyle& style = {});

/// The 7 rows of a glyph, bit 4 = leftmost column. For tests and other renderers (the GUI).
const unsigned char* glyph_rows(char c);

}  // namespace orthoset
