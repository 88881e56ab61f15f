// Exact Euclidean distance transforms of 3D binary volumes (Felzenszwalb & Huttenlocher 2012,
// "Distance transforms of sampled functions", Theory of Computing 8:415).
//
// The squared distance to the nearest feature voxel is separable: a 1D lower envelope of
// parabolas along x, then y, then z gives the exact result in O(n) per line. Spacing may
// differ per axis (anisotropic voxels). Lines are independent and run in parallel (TBB); the
// result does not depend on the thread count. Distances are between voxel centres.
#pragma once

#include <array>
#include <cstdint>

#include "idem/core/array3.hpp"

namespace idem::image {

// Squared distance from each voxel centre to the nearest voxel centre where `feature` != 0, in
// units of spacing² (spacing_zyx = {dz, dy, dx}; {1, 1, 1} gives voxel units). Voxels with no
// feature anywhere in the volume get +infinity.
Array3<float> squared_distance_to(const Array3<std::uint8_t>& feature,
                                  const std::array<double, 3>& spacing_zyx = {1, 1, 1});

// sqrt of squared_distance_to.
Array3<float> distance_to(const Array3<std::uint8_t>& feature,
                          const std::array<double, 3>& spacing_zyx = {1, 1, 1});

// Distance from each voxel where `mask` != 0 to the nearest voxel where it is 0 (the
// "distance map" of a solid phase); 0 on pore voxels.
Array3<float> distance_map(const Array3<std::uint8_t>& mask,
                           const std::array<double, 3>& spacing_zyx = {1, 1, 1});

// Signed distance: outside `inside`, the distance to the nearest inside voxel, minus half a
// voxel; inside, minus (the distance to the nearest outside voxel, minus half a voxel). The
// half-voxel shift puts the zero level midway between the last inside and the first outside
// voxel centre along each axis (for anisotropic voxels, the smallest spacing is used).
Array3<float> signed_distance(const Array3<std::uint8_t>& inside,
                              const std::array<double, 3>& spacing_zyx = {1, 1, 1});

}  // namespace idem::image
