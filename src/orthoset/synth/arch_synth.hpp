// Synthetic dental arches with exact ground truth: `orthoset synth`.
//
// synthesize_arch() builds one arch (upper or lower) as ONE surface like a scan: crowns of the tooth
// types sized from standard tables, emerging from a gum band with a concave gingival groove, interdental
// papillae and tight contacts, closed at the base like a plaster model or open like an intra-oral scan.
// It meshes the implicit surface (arch_field.hpp) with OpenVDB at the voxel size that gives about
// `target_vertices`, makes the labels exact at mesh resolution (the mesh split along the groove's deepest
// line, where the crown and gum fields are equal: those vertices are gingiva; relaxed around it; its
// vertices kept off the contact lines between crowns; docs/synth.md, Labels), then labels every vertex
// with the FDI number of the crown whose field is below the gum's there (gingiva 0) and makes each label
// one connected region (stray islands join their surroundings). The output is a deterministic function of
// the options (same seed, same bytes).
//
// Frames: a single arch is in its own arch frame (arch_layout.hpp: crowns point +z, anterior +y,
// occlusal plane z = 0). synthesize_occlusion() puts both arches in the lower arch's frame (superior +z):
// the upper arch turned 180 degrees about y (crowns point -z), moved into a Class I molar relation and
// down until its crowns touch the lower ones.
#pragma once

#include <cstdint>
#include <string>

#include "orthoset/io/labels.hpp"
#include "orthoset/mesh/mesh.hpp"
#include "orthoset/mesh/progress.hpp"
#include "orthoset/synth/arch_layout.hpp"

namespace orthoset {

struct SynthOptions {
  std::uint64_t seed = 1;
  ArchForm form = ArchForm::kPolynomial;
  double intermolar_width = 0;  ///< mm between first-molar centres; 0 = 47 upper / 42 lower (x tooth_scale)
  double tooth_scale = 1.0;     ///< multiplies every tooth dimension
  int teeth_per_quadrant = 7;   ///< 6, 7 or 8: 12, 14 or 16 teeth per arch
  double curve_of_spee = 1.5;   ///< mm
  MalocclusionOptions malocclusion;  ///< FDI lists may name teeth of both jaws; each arch takes its own
  bool closed = true;            ///< closed flat base (plaster model) or open at the base (intra-oral scan)
  double base_depth = 0;         ///< base below the gum band (mm); 0 = 10 closed, 7 open
  double noise = 0.02;           ///< surface noise amplitude (mm)
  int target_vertices = 100000;  ///< about this many vertices (10k .. 300k)
  ProgressCallback progress = {};
};

struct SynthArch {
  Mesh mesh;
  ToothLabels labels;  ///< one FDI label per vertex, gingiva 0
  ArchLayout layout;   ///< the true tooth poses, in the arch frame
  /// Arch frame -> output frame (identity for a single arch; the occlusion placement for an upper arch
  /// in synthesize_occlusion). Mesh and labels are already in the output frame.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3 translation = Vec3::Zero();
  double voxel_size = 0;  ///< mm, the meshing resolution used
};

/// Throws InvalidInput for invalid options (see make_arch_layout; target_vertices outside 1000..1000000).
SynthArch synthesize_arch(Jaw jaw, const SynthOptions& options);

struct SynthOcclusion {
  SynthArch upper, lower;
  double overjet = 0;    ///< horizontal overlap of the central incisors' edges (mm), + upper ahead
  double overbite = 0;   ///< vertical overlap of the central incisors' edges (mm), + upper below lower edge
  double molar_gap = 0;  ///< smallest crown-to-crown gap found between the arches (mm)
};

SynthOcclusion synthesize_occlusion(const SynthOptions& options);

/// Ground-truth poses as JSON (FDI -> centre, cervical point, occlusal / mesial / buccal axes, width,
/// deviations applied), in the output frame; `arches` are one or two results.
std::string tooth_poses_json(const std::vector<const SynthArch*>& arches, const SynthOptions& options,
                             const SynthOcclusion* occlusion = nullptr);

}  // namespace orthoset
