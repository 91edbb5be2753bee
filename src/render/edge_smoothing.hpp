// Cheap anti-aliasing after rasterisation: softens the stair steps of single-sample pictures.
//
// For each pixel whose luma differs from its 4 neighbours by more than `threshold`, it is mixed with
// the two neighbours across the edge (above/below for a mostly horizontal edge, left/right for a
// vertical one): p' = (1 - w) p + w/2 (a + b). A simplified FXAA without the edge search: ~20-60 ms at
// 1600x1200 on one core, against ~0.4 s of extra CPU for 4x multisampling in llvmpipe
// (bench/render_bench.cpp). Multisampling remains the better-looking choice when time allows.
#pragma once

#include "render/camera.hpp"
#include "render/image.hpp"

namespace orthoset {

struct EdgeSmoothingOptions {
  int threshold = 24;   ///< luma step (0..255) that counts as an edge
  double weight = 0.5;  ///< share of the two across-edge neighbours in the result
};

/// Smooths edges inside `region` of `image` in place.
void smooth_edges(Image& image, const Viewport& region, const EdgeSmoothingOptions& options = {});

}  // namespace orthoset
