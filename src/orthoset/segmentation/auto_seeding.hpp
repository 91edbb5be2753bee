// Automatic seeds: one or more per tooth, numbered, with no click.
//
// 1. The arch frame (arch_frame.hpp): occlusal direction and arch parabola.
// 2. Crown pieces: connected pieces of the surface left when the concave region (k_min below
//    -candidate_threshold) is cut out, plus the parts of the gingiva piece near the local crown level
//    (crowns joined to the gingiva by a weak groove); kept when they have at least min_piece_area of
//    surface, their top lies within max_depth of the local crown level, they do not run along the scan's
//    border, and they lie near the arch curve (or, farther out, are convex like a crown).
// 3. The pieces are partitioned into teeth and numbered in one step (arch_partition.hpp): cusps cut apart
//    by fissures are grouped into their molar, joined incisors are cut apart, gingival pieces left out,
//    by the expected crown widths at each arch position; the jaw is the given one or the one whose widths
//    fit better.
// 4. Each piece (or part) of a tooth gets a seed at its most central vertex, numbered with the tooth's
//    FDI number, so a tooth grows from all of its cusps.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "orthoset/geometry/curvature.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/mesh/mesh.hpp"
#include "orthoset/mesh/topology.hpp"
#include "orthoset/segmentation/arch_frame.hpp"
#include "orthoset/segmentation/arch_partition.hpp"
#include "orthoset/segmentation/jaw_cues.hpp"

namespace orthoset {

struct AutoSeedOptions {
  double candidate_threshold = 0.3;  ///< 1/mm: feature cut for crown pieces
  double min_piece_area = 5.0;       ///< mm²: smaller pieces are specks
  double min_seed_area = 1.0;        ///< mm²: parts of a tooth smaller than this get no seed of their own...
  /// mm: ...nor parts whose top lies deeper than this below the top of their tooth's highest part (a cusp
  /// reaches up nearly as far as the tooth's other cusps; a papilla or a gingival fold grouped with the
  /// tooth lies lower), or than seed_cusp_depth when they are convex like cusps (area-weighted mean k_max
  /// at least seed_cusp_kmax). Measured against the tooth's own top, and a molar's distal cusps often lie
  /// 2-2.5 mm down (the crown level, the highest surface within 4.5 mm along the arch, is a neighbour's or
  /// the mesial cusp's); the flat parts that deep are an incisor's labial face or gingiva, whose seed
  /// floods the gingiva in the first pass. Whole corpus: docs/segmentation.md, "Automatic seeding, round
  /// 13". Also: passes count as grooves between pieces whose tops lie within this of the crown level.
  double seed_top_depth = 2.0;
  double seed_cusp_depth = 2.5;    ///< mm
  double seed_cusp_kmax = 0.45;    ///< 1/mm
  double max_depth = 10.0;         ///< mm: a crown's top lies at most this far below the local crown level
  double max_arch_offset = 25.0;   ///< mm: pieces farther from the arch curve are gingiva
  double flat_arch_offset = 14.0;  ///< mm: pieces farther than this need crown-like convexity...
  double min_crown_kmax = 0.33;    ///< 1/mm: ...a mean k_max of at least this
  double gum_cut_depth = 4.0;     ///< mm: parts of the gingiva piece this close to the crown level are crowns
  int max_border_vertices = 10;   ///< pieces with more scan-border vertices are gingiva...
  bool cut_border_pieces = true;  ///< ...and their parts near the crown level are crowns, as for the largest
  double crown_top_depth = 3.0;   ///< mm: pieces whose top is within this of the crown level are crowns
  double max_top_depth = 5.0;     ///< mm: pieces whose top lies deeper are gingiva
  double crown_curve_offset = 5.0;  ///< mm from the arch curve: crowns...
  double max_curve_offset = 10.0;   ///< mm: ...and farther, gingiva
  double palate_offset = 12.0;      ///< mm lingual of the arch curve: the palate (upper jaw)
  /// Jaw (when not given): upper when bias + palate_weight * palate_fraction + cost_weight * (lower cost -
  /// upper cost) - bend_weight * occlusal_bend (in 1/m) + front_weight * front_narrow + the profile
  /// weights . incisal_profile > 0 (logistic fit on the corpus: docs; jaw_cues.hpp).
  double jaw_bias = -2.44;
  double jaw_palate_weight = 13.55;  ///< per unit of palate_fraction
  double jaw_cost_weight = 0.270;    ///< per mm-equivalent of partition cost
  double jaw_bend_weight = 0.734;    ///< per 1/m of occlusal bend
  double jaw_front_weight = -1.528;  ///< per narrow front piece
  std::array<double, 3> jaw_profile_weights = {0.105, -2.325, 0.698};  ///< per mm of each span's height
  FrontPieceOptions front = {};
  IncisalProfileOptions profile = {};
  double bend_band = 6.0;  ///< mm either side of the crown curve: the surface whose tops give the bend
  double discard_per_area = 0.12;   ///< cost of leaving a piece out, per mm² of it (arch_partition.hpp)...
  double discard_area_cap = 100.0;  ///< mm²: ...counting at most this much of its area
  double subdivide_width = 9.0;     ///< mm of arch: wider pieces are cut again (several crowns joined)...
  std::vector<double> subdivide_concavity = {0.15, 0.08};  ///< 1/mm: ...where k_min < -this...
  std::vector<double> subdivide_depth = {2.5, 1.5};        ///< mm: ...then below the local crown level - this
  double subdivide_min_area = 6.0;  ///< mm²: smaller parts of a cut piece are left out
  /// A part cut out at the second depth or deeper (where the piece being cut lies above the crown level -
  /// the depth before it, on the crowns) costs, left out of every tooth, the area of the surface of that
  /// piece nearest to it along the surface (discard_per_area), not its own area: the cut can leave of a
  /// crown that stands lower than a neighbour (the crown level is the highest surface within 4.5 mm along
  /// the arch: a premolar next to a canine's cusp) only its cusp tips, which alone are cheaper to leave out
  /// than to make a tooth of (the beta-form synthetic upper arch seed 6: 14's two tips of 7.6 and 8.3 mm²,
  /// 14 grown into 15). On the corpus (round 18) 9 automatic scans change, 6 teeth fewer are missed: docs.
  bool subdivide_room = true;
  bool mirror_midline = true;  ///< search the midline near the arch's mirror axis too
  bool low_pieces = true;      ///< pieces with their top deeper than this are low (arch_partition.hpp)
  /// mm below the crown level; crown_top_depth's value: a piece that is not a crown is measured as
  /// gingiva (3.5 left a 40 mm gingival strip 3.3-3.5 mm deep behind the demo's 47 untrimmed, so no group
  /// over it was narrow enough and 47 was never seeded; whole corpus unchanged: IoU 0.9207 -> 0.9206).
  double low_piece_depth = 3.0;
  double pass_max_depth = 8.0;  ///< mm below the crown level: deeper passes between pieces are not searched
  double pass_radius = 15.0;    ///< mm from a piece's centroid: the search for passes stays within
  PartitionOptions partition = {};
};

struct ToothCandidate {
  std::vector<int> vertices;
  Vec3 centroid = Vec3::Zero();       ///< mm
  double area = 0;                    ///< mm²
  double arch_position = 0;           ///< mm, signed arc length of the centroid
  double arch_min = 0, arch_max = 0;  ///< mm, extent along the arch
  int seed = -1;           ///< most central vertex of its largest part with a seed (seed_top_depth)
  double seed_area = 0;    ///< mm²: area of that part
  std::vector<int> seeds;  ///< one per part (piece) of the tooth
  Vec3 crown_centroid = Vec3::Zero();  ///< mm: area-weighted centroid of the parts with a seed
  int fdi = 0;                         ///< FDI number
};

/// The highest pass between two crown pieces (auto_seeding.cpp, `piece_passes`): of the paths from one to
/// the other through surface that belongs to no piece, the one whose lowest vertex is highest.
struct PiecePass {
  int a = -1, b = -1;  ///< pieces (a < b), indices into AutoSeeds::pieces
  double height = 0;   ///< mm: the pass's lowest vertex, relative to the local crown level (<= 0 mostly)
};

struct AutoSeeds {
  ArchFrame frame;
  CrownCurve curve;                       ///< through the crowns; arch positions are along it
  Jaw jaw = Jaw::kUnknown;                ///< given or chosen
  double upper_cost = 0, lower_cost = 0;  ///< partition costs of both jaws when the jaw was not given
  double palate_fraction = 0;  ///< share of the surface area lying inside the arch, palate_offset lingual
  double occlusal_bend = 0;    ///< 1/mm: d of the crown tops' fit h = a + b s + c |s| + d s² along the arch
  int front_narrow = 0;        ///< narrow crown pieces near the mirror axis (jaw_cues.hpp; jaw not given)
  std::array<double, 3> incisal_profile{};  ///< mm, around the mirror axis (jaw_cues.hpp; jaw not given)
  double jaw_score = 0;                     ///< > 0: upper (when the jaw was not given)
  double midline = 0;                       ///< mm: arch position of the midline chosen by the partition
  double mirror_axis = 0;                   ///< mm: arch position of the arch's mirror axis (arch_frame.hpp)
  std::vector<ToothCandidate> teeth;        ///< ordered along the arch (ascending arch_position)
  std::vector<std::vector<int>> pieces;     ///< the crown pieces given to the partition (their vertices)
  std::vector<double> piece_tops;           ///< mm: each piece's highest vertex relative to the crown level
  std::vector<PiecePass> passes;            ///< between pieces within reach of each other
  /// Jaw not given: what find_tooth_seeds would return with the other jaw given, made on call from the
  /// partition already made for it (the jaw check's rerun, automatic_segmentation.cpp); empty otherwise. It
  /// refers to the mesh, topology and curvature given: call it only while they live.
  std::function<AutoSeeds()> other_jaw;
};

AutoSeeds find_tooth_seeds(const Mesh& mesh, const MeshTopology& topo, const Curvature& curvature,
                           const AutoSeedOptions& options = {}, Jaw jaw = Jaw::kUnknown);

}  // namespace orthoset
