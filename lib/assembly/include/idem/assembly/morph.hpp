// The morphology series (paper §3, Fig. 2): each grain morphs from its imaged shape (M01) to the
// sphere of the same volume (M20).
//
// Member blend t ∈ [0, 1] (M01: t = 0, M20: t = 1):
//   1. φ_t(x) = (1 − t)·φ_grain(x) + t·(|x| − R) in the grain's body frame (origin at its centre
//      of mass), R = (3V/4π)^(1/3) the equal-volume radius. A blend of two signed distances is
//      not a distance, so:
//   2. φ_t < 0 is rasterised at the grain's own grid spacing and run through the same pipeline
//      as a CT grain (levelset::build_shape: exact signed EDT, Gaussian smoothing, principal
//      frame, body grid, nodes, morphology), which re-distances it;
//   3. with the volume held to the grain's (target_volume): φ is shifted by the constant that
//      makes the smoothed-Heaviside volume equal V, so every member has the grain's mass.
// Sphericity and roundness rise with t because the blend pulls every point of the surface
// towards the sphere and shrinks every corner's curvature.
#pragma once

#include "idem/levelset/grain_shape.hpp"

namespace idem::assembly {

// Scaling a grain is levelset::scale_shape (grain_shape.hpp).

// Member `t` of the grain's series, in the grain's body frame: the result's `centroid` and
// `orientation` place its own principal frame in the grain's body frame (both ≈ identity).
// `options.target_volume` is set to the grain's volume.
levelset::GrainShape morph_toward_sphere(const levelset::GrainShape& grain, double t,
                                         levelset::ShapeOptions options);

}  // namespace idem::assembly
