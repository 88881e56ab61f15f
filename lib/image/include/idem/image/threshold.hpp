// Binarisation of a CT volume into solid and pore: the intensity histogram, Otsu's threshold
// (N. Otsu 1979, "A threshold selection method from gray-level histograms", IEEE Trans. SMC 9:62),
// the threshold that gives a target porosity, and 3D hole filling.
//
// Intensities are 16-bit (8-bit images keep their values 0..255). A threshold t splits the
// volume into pore (value <= t) and solid (value > t), so grains are the bright phase; inputs
// with dark grains are inverted when read (SegmentOptions::invert).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "idem/core/array3.hpp"

namespace idem::image {

// 65536 bins, one per 16-bit value. Parallel over slices; the counts are exact.
std::vector<std::uint64_t> histogram16(const Array3<std::uint16_t>& image);

// Otsu's threshold: the t maximising the between-class variance w0 w1 (mu0 - mu1)^2 of the
// classes {<= t} and {> t}. When the maximum is a plateau (empty bins between two modes), the
// middle of the plateau, so that the threshold sits between the modes rather than at the edge
// of one. Returns -1 for an empty histogram or a single occupied bin.
int otsu_threshold(const std::vector<std::uint64_t>& histogram);

// The t whose pore fraction (count of values <= t over the total) is closest to
// `target_porosity` (in [0, 1]); ties go to the lower t. Returns -1 when the target is closer
// to 0 than any t gives (every voxel solid).
int porosity_threshold(const std::vector<std::uint64_t>& histogram, double target_porosity);

// The fraction of the histogram at or below t.
double pore_fraction(const std::vector<std::uint64_t>& histogram, int t);

// 1 where image > t (solid), 0 elsewhere. Parallel over slices.
Array3<std::uint8_t> binarise(const Array3<std::uint16_t>& image, int t);

// Fills enclosed pores in place: pore voxels (0) that are not connected to the volume's faces
// through pore become solid (1). Pore connectivity is the dual of the solid's: 6 when grains
// are 26-connected, 26 when they are 6-connected (solid_connectivity 26 or 6), so that a pore
// never leaks between two solid voxels that the solid counts as joined. Returns the number of
// voxels filled. Sequential breadth-first flood from the faces (its result is unique).
std::uint64_t fill_holes(Array3<std::uint8_t>& mask, int solid_connectivity = 26);

}  // namespace idem::image
