#include "render/overlay.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "render/font.hpp"

namespace orthoset {

std::vector<LegendEntry> label_legend(const std::vector<int>& labels) {
  std::map<int, bool> present;
  for (const int l : labels) present[l] = true;
  std::vector<LegendEntry> out;
  for (const auto& [l, unused] : present) {
    out.push_back({l == 0 ? std::string("gum") : std::to_string(l), fdi_color(l)});
  }
  return out;
}

int overlay_text_scale(int image_height) {
  return std::max(1, (image_height + 200) / 400);
}

namespace {

int panel_width(const Scene& scene, int width, int height) {
  if (!scene.color_bar && scene.legend.empty()) return 0;
  const int s = overlay_text_scale(height);
  // Room for a bar (or swatch) and a label of ~8 characters, at least 12% of the picture.
  return std::min(width / 3, std::max(width * 12 / 100, (14 + 6 * 10) * s + 30 * s));
}

}  // namespace

Viewport scene_viewport(const Scene& scene, int width, int height) {
  return {0, 0, std::max(width - panel_width(scene, width, height), 1), height};
}

std::string format_tick(double v, double span) {
  const double mag = span > 0.0 ? std::floor(std::log10(span)) : 0.0;
  const int decimals = std::clamp(static_cast<int>(2.0 - mag), 0, 6);
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;  // no "-0.00"
  return fmt::format("{:.{}f}", v, decimals);
}

void draw_overlays(Image& image, const Scene& scene) {
  const int s = overlay_text_scale(image.height);
  const Viewport vp = scene_viewport(scene, image.width, image.height);
  const int panel_x = vp.x + vp.width;
  const TextStyle text{s, {30, 30, 30, 255}};
  const Color frame{60, 60, 60, 255};
  int y_cursor = image.height / 10;

  if (scene.color_bar) {
    const ColorBar& bar = *scene.color_bar;
    const int bar_w = 14 * s;
    const int bar_h = image.height * 45 / 100;
    const int x0 = panel_x + 8 * s;
    int y0 = y_cursor;
    if (!bar.title.empty()) {
      // The title may be wider than the panel: right-align it to the picture's edge when needed.
      const int tw = text_width(bar.title, text);
      const int tx = std::min(x0, image.width - tw - 4 * s);
      draw_text(image, std::max(tx, 0), y0, bar.title, text);
      y0 += text_height(text) + 6 * s;
    }
    const double span = bar.range.max - bar.range.min;
    for (int y = 0; y < bar_h; ++y) {
      const double t = 1.0 - static_cast<double>(y) / std::max(bar_h - 1, 1);  // max at the top
      image.fill_rect(x0, y0 + y, x0 + bar_w, y0 + y + 1, colormap_color(bar.range.map, t));
    }
    // Frame.
    image.fill_rect(x0 - 1, y0 - 1, x0 + bar_w + 1, y0, frame);
    image.fill_rect(x0 - 1, y0 + bar_h, x0 + bar_w + 1, y0 + bar_h + 1, frame);
    image.fill_rect(x0 - 1, y0, x0, y0 + bar_h, frame);
    image.fill_rect(x0 + bar_w, y0, x0 + bar_w + 1, y0 + bar_h, frame);
    const int ticks = std::max(bar.ticks, 2);
    for (int i = 0; i < ticks; ++i) {
      const double f = static_cast<double>(i) / (ticks - 1);
      const double v = bar.range.max - f * span;
      const int ty = y0 + static_cast<int>(std::lround(f * (bar_h - 1)));
      image.fill_rect(x0 + bar_w, ty, x0 + bar_w + 4 * s, ty + std::max(s / 2, 1), frame);
      draw_text(image, x0 + bar_w + 6 * s, ty - text_height(text) / 2, format_tick(v, span), text);
    }
    y_cursor = y0 + bar_h + 16 * s;
  }

  if (!scene.legend.empty()) {
    const int sw = 10 * s;
    const int row = std::max(sw, text_height(text)) + 4 * s;
    const int x0 = panel_x + 8 * s;
    // Two columns when the list would run off the bottom.
    const int rows_fit = std::max((image.height - y_cursor - 8 * s) / row, 1);
    const int columns = static_cast<int>(scene.legend.size()) > rows_fit ? 2 : 1;
    const int col_w = (image.width - x0) / columns;
    for (size_t i = 0; i < scene.legend.size(); ++i) {
      const int c =
          columns == 2 ? static_cast<int>(i) / ((static_cast<int>(scene.legend.size()) + 1) / 2) : 0;
      const int r = columns == 2 ? static_cast<int>(i) % ((static_cast<int>(scene.legend.size()) + 1) / 2)
                                 : static_cast<int>(i);
      const int x = x0 + c * col_w;
      const int y = y_cursor + r * row;
      image.fill_rect(x - 1, y - 1, x + sw + 1, y + sw + 1, frame);
      image.fill_rect(x, y, x + sw, y + sw, scene.legend[i].color);
      draw_text(image, x + sw + 5 * s, y + (sw - text_height(text)) / 2, scene.legend[i].text, text);
    }
  }

  if (!scene.caption.empty()) draw_text(image, 8 * s, 8 * s, scene.caption, text);
}

}  // namespace orthoset
