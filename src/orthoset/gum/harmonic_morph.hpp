// The second gum morph to measure the paper's RBF against: harmonic (order 1) or biharmonic (order 2)
// extension of the tooth motions over the gum surface.
//
// The displacement u of the free gum vertices solves L u = 0 (harmonic) or L M^-1 L u = 0 (biharmonic)
// on the gum, L the cotangent Laplacian of the whole arch surface (weights clamped at 0 so the discrete
// maximum principle holds), M the lumped (barycentric) vertex areas. Dirichlet data: every tooth
// vertex moves with its tooth (for order 2 the crown's second ring then fixes the slope at the margin,
// so the gum leaves the crown tangentially), the scan border and the gum farther than `fixed_distance`
// from every margin stay put. The operator is geodesic: it follows the surface, unlike the Euclidean
// RBF, so gum on the far side of a thin ridge does not follow a tooth it is merely close to in space.
//
// Cost: one sparse Cholesky factorisation (SuiteSparse CHOLMOD supernodal when built with it, else Eigen
// SimplicialLLT) of the free-vertex block
// and 4 solves per tooth at precompute; updates as in gum_morph.hpp.
#pragma once

#include "orthoset/gum/gum_morph.hpp"
#include "orthoset/mesh/progress.hpp"

namespace orthoset {

struct HarmonicMorphOptions {
  int order = 2;                   ///< 1 = harmonic, 2 = biharmonic
  double fixed_distance = 8.0;     ///< mm; gum farther than this (straight line) from every margin is fixed
  double weight_tolerance = 1e-5;  ///< mm; see gather_weights
  ProgressCallback progress = {};
};

/// Blend weights of the (bi)harmonic morph. Throws InvalidInput on bad options or parts of another
/// arch, Error when the system cannot be factorised (e.g. a free gum component with no fixed vertex).
GumWeights harmonic_gum_weights(const Mesh& arch, const ArchParts& parts,
                                const HarmonicMorphOptions& options = {});

}  // namespace orthoset
