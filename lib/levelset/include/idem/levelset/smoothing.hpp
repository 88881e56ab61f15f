// Gaussian smoothing of a signed distance field (paper §2.1, step 2: "Gaussian filtering on the
// signed distance field to compute the smoothed distance field").
//
// Separable: OpenCV's sepFilter2D along x and y on each z slice, then along z on the volume
// viewed as an nz x (ny·nx) image. The standard deviation is physical (m), so anisotropic voxels
// get a per-axis σ in voxels; the kernel is truncated at 4σ (each axis at least 3 taps) and
// renormalised. Borders replicate the edge value: callers pad the field so that what matters
// lies more than 4σ from the border. Deterministic (no thread-count dependence).
#pragma once

#include <array>

#include "idem/core/array3.hpp"

namespace idem::levelset {

// Smooths `phi` ([z][y][x], any unit) in place with a Gaussian of standard deviation `sigma`
// (m) on voxels of `spacing_zyx` (m). sigma = 0 leaves it unchanged.
void gaussian_smooth(Array3<float>& phi, const std::array<double, 3>& spacing_zyx, double sigma);

// Voxels of padding needed on each side along each axis (z, y, x) so that the smoothing kernel
// of `sigma` (m) never reaches the border from a region `reach` (m) beyond the zero level.
std::array<int, 3> smoothing_padding(const std::array<double, 3>& spacing_zyx, double sigma, double reach);

}  // namespace idem::levelset
