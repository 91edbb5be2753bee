// Cutting a labelled arch into tooth crowns and gum that share their boundary vertices exactly.
//
// Input: the scan mesh and one FDI label per vertex (0 = gingiva; Teeth3DS form) or one per face.
// Output: a clean partition of the FACES of the mesh into teeth and gum such that
//   - every tooth is one edge-connected patch with exactly one boundary loop (its gingival margin),
//     a topological disk when the scan is;
//   - no vertex is shared by two teeth: where two labelled crowns touch, the faces at the contact are
//     handed to the gum, so an interdental papilla separates every pair of teeth and can stretch when
//     they move apart;
//   - no tooth touches the border of an open (intra-oral) scan;
//   - the gum is every remaining face. Crown faces + gum faces = the original faces, and the margin
//     vertices are the same vertex indices in both, so crown and gum together are the original surface.
// Cleaning (iterated until nothing changes): a face takes label L when at least two of its vertices
// carry L, else gum; each tooth keeps its largest component; gum islands enclosed by one tooth join it;
// faces at vertices touching two teeth or the scan border go to the gum; a vertex around which a tooth
// forms several fans (a pinch) takes all its faces into the tooth; teeth left with fewer than
// `min_tooth_faces` faces are dropped (listed in `dropped`).
#pragma once

#include <vector>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

struct ExtractionOptions {
  int min_tooth_faces = 20;     ///< smaller teeth are dropped to the gum
  int max_cleanup_rounds = 50;  ///< cleaning stops after this many rounds (it converges in a few)
};

/// One tooth crown cut out of the arch.
struct ToothPart {
  int fdi = 0;
  Mesh crown;                   ///< the open crown surface (this tooth's faces, local vertex indices)
  std::vector<int> vertex_map;  ///< crown vertex -> arch vertex
  std::vector<int> margin;      ///< gingival margin: ordered loop of arch vertex indices (crown orientation)
};

struct ArchParts {
  std::vector<int> face_label;      ///< per arch face: FDI of its tooth, 0 = gum (after cleaning)
  std::vector<int> vertex_tooth;    ///< per arch vertex: index into `teeth` of the tooth owning it, -1 = gum
  std::vector<ToothPart> teeth;     ///< ascending FDI
  Mesh gum;                         ///< the gum faces (local vertex indices)
  std::vector<int> gum_vertex_map;  ///< gum vertex -> arch vertex
  std::vector<bool> is_margin;      ///< per arch vertex: on a gingival margin (shared by a crown and the gum)
  std::vector<int> dropped;         ///< FDI labels given that were dropped (too small after cleaning)
};

/// Per-face labels from per-vertex labels: a face takes L != 0 when at least two of its corners have L.
/// Throws InvalidInput when the label count differs from the vertex count.
std::vector<int> face_labels_from_vertex_labels(const Mesh& mesh, const std::vector<int>& vertex_labels);

/// Cleans per-face labels (rules above) and cuts the arch. Throws InvalidInput when the label count
/// differs from the face count or no tooth remains. O(F) per cleaning round.
ArchParts extract_parts_from_face_labels(const Mesh& mesh, std::vector<int> face_labels,
                                         const ExtractionOptions& options = {});

/// The same from per-vertex labels (Teeth3DS `labels`).
ArchParts extract_parts(const Mesh& mesh, const std::vector<int>& vertex_labels,
                        const ExtractionOptions& options = {});

}  // namespace orthoset
