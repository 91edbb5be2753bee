// The per-tooth checks of automatic mode's last floods: which teeth's regrown regions ran off the grooves
// that bounded them before (AutomaticOptions::final_central_flood), and which lost most of the region they
// had (AutomaticOptions::clicked_keep_share).
#pragma once

#include <map>
#include <span>
#include <vector>

#include "orthoset/mesh/topology.hpp"

namespace orthoset {

/// For every tooth (label > 0) with a gum outline: the share of its gum outline (its vertices with a
/// gingiva neighbour, label 0) that lies on the feature region or next to it (one ring). A region bounded
/// by the gingival groove has nearly all of it there; a region that flooded the gum past a weak groove
/// ends in the open gum, off it. `feature`: per vertex, nonzero on the feature region.
std::map<int, double> gum_outline_groove_shares(const MeshTopology& topo, std::span<const int> labels,
                                                std::span<const char> feature);

/// The teeth whose region after a flood (`after`) runs off the grooves: its gum outline's groove share
/// (gum_outline_groove_shares) is under `min_share` and under the share its region had before the flood
/// (`before`; a tooth with no gum outline before has share 1). Ascending FDI.
std::vector<int> teeth_off_their_grooves(const MeshTopology& topo, std::span<const int> before,
                                         std::span<const int> after, std::span<const char> feature,
                                         double min_share);

/// The teeth that a flood shrank: those whose region after it (`after`) keeps under `min_share` of the
/// vertices that held its number before (`before`), split by where most of what it lost went: to the
/// gingiva (label <= 0 after) or to other teeth. Ascending FDI each.
struct ShrunkTeeth {
  std::vector<int> to_gum;    ///< lost more to the gingiva than to the other teeth
  std::vector<int> to_teeth;  ///< the rest
};
ShrunkTeeth teeth_shrunk_by_a_flood(std::span<const int> before, std::span<const int> after,
                                    double min_share);

}  // namespace orthoset
