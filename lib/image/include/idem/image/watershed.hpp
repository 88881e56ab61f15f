// Marker-controlled watershed of the solid phase on its distance map, the classic way to split
// touching grains (Beucher & Meyer 1993, "The morphological approach to segmentation: the
// watershed transformation"):
//
//  1. markers: the regional maxima of the h-maxima transform of the distance map D,
//     HMAX_h(D) = R_D(D - h), the morphological reconstruction by dilation of D - h under D
//     (Soille 2003, "Morphological Image Analysis", §6.3.3). A maximum of D survives as a marker
//     only if reaching a higher maximum means descending by at least h, so the shallow maxima
//     that rough or elongated grains produce do not each seed a grain. The reconstruction is
//     Vincent's hybrid algorithm (L. Vincent 1993, "Morphological grayscale reconstruction in
//     image analysis: applications and efficient algorithms", IEEE Trans. Image Proc. 2:176):
//     a raster and an anti-raster scan, then a FIFO for what the scans left.
//  2. flooding: Meyer's priority flood on -D restricted to the solid (F. Meyer 1991, "Un
//     algorithme optimal de ligne de partage des eaux"): voxels are taken in order of decreasing
//     D, each joining the grain of the neighbour that reached it first. No watershed lines are
//     kept, so every solid voxel gets a grain.
//
// The order-dependent parts (the reconstruction's FIFO, the plateau search, the flood) are
// sequential with a fixed visiting order: raster order, then first-in first-out within a
// level; the parts that are pure functions of their input (the max filter that rules out most
// voxels before the plateau search) run in parallel. Labels therefore do not depend on the
// thread count. Only voxels where D > 0 (the solid) take part; the distance map is an exact
// EDT in voxel units (image::distance_map), whose values are square roots of integers: the
// flood's priority levels are those integers, D^2.
#pragma once

#include <cstdint>

#include "idem/core/array3.hpp"

namespace idem::image {

// Markers of the h-maxima of `distance` (voxel units), h in voxels (>= 0; 0 keeps every
// regional maximum). connectivity: 6 or 26, for the reconstruction and for the maxima's
// plateaus. Returns 0 off the markers and 1..count on them, numbered in raster order of their
// first voxel; `count` (optional) receives the number of markers.
Array3<std::uint32_t> h_maxima_markers(const Array3<float>& distance, double h, int connectivity,
                                       std::uint32_t* count = nullptr);

// Floods the solid (distance > 0) from `labels`, which holds markers on entry (0 elsewhere)
// and the grain of every solid voxel on return (pore stays 0). Solid voxels that no marker can
// reach (a solid component without a marker) stay 0.
void watershed_from_markers(const Array3<float>& distance, Array3<std::uint32_t>& labels, int connectivity);

}  // namespace idem::image
