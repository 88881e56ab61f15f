// Re-distancing: makes a field a true signed distance to its own zero level set (|∇φ| = 1).
//
// The exact EDT of a voxel mask is exact between voxel centres, but the signed distance built
// from it (image::signed_distance) puts the surface half a voxel beyond the last inside centre
// along every direction. That is right for a face aligned with the grid and too far for an
// oblique one: near a curved surface φ is pulled towards zero on both sides by up to ~0.4
// voxel, and its gradient there is ~0.9 instead of 1 (a level-set sphere: |∇φ| = 0.90 at its
// surface at 20 to 40 voxels per diameter; bench/dem_bench.sh, dem_levelset_gradient.csv).
// The DEM's per-node force −kφ∇φ reads φ as a depth, so such a field is ~10 % softer than the
// contact law says, and the work it does is not the ½kφ² it stores.
//
// redistance() replaces φ, within `exterior_band` voxels of its zero level on either side, by the
// distance to the zero level of φ's own trilinear interpolant: from each voxel, Newton
// projection along the gradient (x ← x − φ∇φ/|∇φ|², steps of at most a voxel, until |φ| < 1e-5
// voxel) reaches the surface, and the distance travelled, with φ's sign, is the new value (a
// voxel whose projection does not converge, on a flat or saddle-shaped stretch, keeps its value).
// Deeper inside, OpenVDB's fast sweeping (dilateSdf) extends the distance from that band; farther
// outside φ keeps its input values. The surface moves only by the re-interpolation of the new
// values (second order in the voxel size). Against the distance
// to the zero level's triangle mesh (OpenVDB levelSetRebuild, used before), on a 24:16:10
// ellipsoid at 10, 20 and 40 voxels per diameter (bench_shape): 1.8, 2.8 and 2.6 times faster;
// mean |∇φ| on the surface 1.018, 1.009, 0.9996 (mesh 0.993, 1.003, 0.998); inertia, Krumbein
// and Wadell sphericity closer to the closed forms at every resolution. All in voxel units.
#pragma once

#include <array>

#include "idem/core/array3.hpp"

namespace idem::levelset {

// φ (z, y, x; negative inside; metres) on isotropic voxels of edge `spacing`. NumericalError if
// the field has no zero crossing.
void redistance(Array3<float>& phi, double spacing, double exterior_band);

}  // namespace idem::levelset
