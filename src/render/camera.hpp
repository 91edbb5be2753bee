// Cameras for the standard dental views, computed from the mesh.
//
// The arch frame: `occlusal` points from the gum toward the biting surfaces of the crowns (the
// smallest-variance axis of the arch, or of the tooth centroids when labels are given), `anterior`
// toward the incisors, `left` toward the PATIENT's left. With FDI labels all three come from the teeth
// (quadrants 2/3 are the patient's left); without labels the occlusal sign comes from the surface
// (an open scan's area-weighted normal sum points to the crowns; a closed model's flat base faces away
// from them), the anterior sign from the skew of the U-shape (its two legs point back), and the
// patient's left from the handedness rule, which needs the jaw (crowns point down in an upper jaw):
// upper: left = anterior x occlusal, lower: left = occlusal x anterior.
//
// Views (orthographic; the picture's up direction in brackets):
//   occlusal  looking at the biting surfaces along -occlusal     (anterior: incisors at the top)
//   frontal   looking at the incisors from the front, along -anterior (superior: the patient's head up)
//   left      looking at the patient's left side, along -left     (superior)
//   right     looking at the patient's right side, along +left    (superior)
// where superior = -occlusal for an upper jaw and +occlusal for a lower one.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "orthoset/io/labels.hpp"
#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

struct ArchFrame {
  Vec3 center = Vec3::Zero();     ///< mm, centroid of the surface
  Vec3 occlusal = Vec3::UnitZ();  ///< unit
  Vec3 anterior = Vec3::UnitY();  ///< unit, orthogonal to occlusal
  Vec3 left = Vec3::UnitX();      ///< unit, the patient's left, orthogonal to both
  Jaw jaw = Jaw::kUpper;          ///< the jaw the frame assumed
  bool from_labels = false;       ///< true when the FDI labels gave the axes
};

struct ArchFrameOptions {
  /// FDI label per vertex of the mesh (0 = gingiva); empty = estimate from the geometry alone.
  std::vector<int> labels;
  /// Jaw of the arch; kUnknown takes it from the labels (quadrants 1/2 upper, 3/4 lower), else upper.
  Jaw jaw = Jaw::kUnknown;
  /// Turns the estimated occlusal axis around (for a scan the label-free estimate gets wrong).
  bool flip_occlusal = false;
};

/// Throws InvalidInput for an empty mesh or labels of another length than the vertex count.
ArchFrame estimate_arch_frame(const Mesh& mesh, const ArchFrameOptions& options = {});

enum class DentalView { kOcclusal, kFrontal, kLeft, kRight };
/// "occlusal", "frontal", "left", "right" -> the view; InvalidInput otherwise.
DentalView parse_dental_view(const std::string& name);
std::string to_string(DentalView view);

/// An orthographic camera. Picture coordinates: x to the right, y down, (0, 0) = top-left pixel corner.
struct Camera {
  Vec3 target = Vec3::Zero();     ///< mm, the point at the picture's centre
  Vec3 forward = -Vec3::UnitZ();  ///< unit viewing direction
  Vec3 up = Vec3::UnitY();        ///< unit, orthogonal to forward: the picture's up
  double half_height = 50.0;      ///< mm visible from the centre to the top edge
  double near_distance = 1.0;     ///< mm from the eye to the near clipping plane
  double far_distance = 1000.0;   ///< mm from the eye to the far clipping plane
  double eye_distance = 500.0;    ///< mm from the eye to the target
  Vec3 right() const { return forward.cross(up).normalized(); }
  Vec3 eye() const { return target - eye_distance * forward; }
};

/// A rectangle of the picture in pixels (x, y = its top-left corner).
struct Viewport {
  int x = 0, y = 0, width = 1, height = 1;
};

struct FitOptions {
  double margin = 0.05;  ///< fraction of the viewport left free on each side
};

/// The camera of `view` that frames every vertex of `meshes` in a viewport of `aspect` = width/height.
Camera dental_camera(const ArchFrame& frame, DentalView view, const std::vector<const Mesh*>& meshes,
                     double aspect, const FitOptions& options = {});

/// Where p lands: (x, y) in picture pixels (continuous; pixel (i, j) covers [i, i+1) x [j, j+1)) and
/// z = depth along the view direction in mm from the eye.
Vec3 project(const Camera& camera, const Viewport& viewport, const Vec3& p);

}  // namespace orthoset
