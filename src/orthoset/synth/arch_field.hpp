// The implicit surface of one synthetic arch: crowns, gum and (closed option) base, in the arch frame.
//
//   gum   = smooth union of the gum band (a rounded ridge swept along the arch curve, sloping outwards
//           apically, ending behind the last tooth), each tooth's gum collar (scalloped margin and
//           interdental papillae) and, for the upper jaw, the palate vault
//   teeth = union of the crowns (tight smooth union at the contacts)
//   arch  = smooth_min(gum, teeth, gum_blend): the concave gingival groove where a crown meets the gum
//   field = max(arch, base_z - z) + noise: cut flat at the base (a plaster model's base; the open
//           option removes that base afterwards), plus smooth value noise like scanner noise.
// Distance-like (|grad| <= about 2), negative inside. Evaluation is thread-safe and allocation-free.
#pragma once

#include <cstdint>

#include "orthoset/synth/arch_distance.hpp"
#include "orthoset/synth/arch_layout.hpp"

namespace orthoset {

struct ArchFieldOptions {
  double base_depth = 10;    ///< base plane below the lowest gum-band top (mm)
  double noise = 0.02;       ///< amplitude of the surface noise (mm); 0 = none
  double gum_blend = 0.8;    ///< fillet radius between crowns and gum (mm)
  double tooth_blend = 0.3;  ///< smooth-union width between neighbouring crowns (mm)
  double palate_depth = 8;   ///< upper jaw: palate vault depth below the gum band (mm)
  std::uint64_t seed = 1;    ///< noise phase
};

class ArchField {
 public:
  ArchField(const ArchLayout& layout, const ArchFieldOptions& options);

  /// The surface field (mm): arch, base cut and noise.
  double operator()(const Vec3& p) const;

  /// Which part the surface near p belongs to: the closest crown (index into layout.teeth, -1 if none
  /// is within reach) and the noise-free crown and gum fields there (mm).
  struct Parts {
    int tooth = -1;
    double tooth_distance = 1e9;
    double gum_distance = 1e9;
  };
  Parts parts(const Vec3& p) const;
  /// The noise-free field of crown `tooth` alone (index into layout.teeth), mm.
  double crown(const Vec3& p, int tooth) const;

  /// Box holding the whole surface (mm).
  BoundingBox bounds() const;
  /// Height of the base plane (mm).
  double base_z() const noexcept { return base_z_; }
  const ArchLayout& layout() const noexcept { return layout_; }

 private:
  double band(const Vec3& p) const;
  double noise(const Vec3& p) const;
  struct Eval {
    double gum, teeth;
    int tooth;
    double best_tooth;
  };
  Eval evaluate(const Vec3& p) const;

  const ArchLayout& layout_;
  ArchFieldOptions options_;
  ArchDistanceGrid grid_;
  std::vector<Eigen::Matrix3d> to_local_;
  std::vector<Vec3> sphere_centre_;
  std::vector<double> sphere_radius_;
  double base_z_ = 0;
  double palate_top_ = 0, palate_depth_ = 0, palate_back_y_ = 0;
  std::uint64_t noise_seed_ = 0;
};

}  // namespace orthoset
