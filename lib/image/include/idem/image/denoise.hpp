// Denoising of CT volumes before thresholding, with OpenCV's filters applied slice by slice
// (in the x-y plane; OpenCV has no 3D median or non-local means). Slices are independent and
// run in parallel; each slice's result does not depend on the thread count.
//
//  - median: cv::medianBlur, a 3x3 or 5x5 median (the sizes OpenCV supports for 16-bit data).
//    Removes impulse noise and keeps edges; cheap.
//  - non-local means: cv::fastNlMeansDenoising (Buades, Coll & Morel 2005, "A non-local
//    algorithm for image denoising", CVPR), 16-bit with the L1 patch distance, 7x7 patches
//    searched in a 21x21 window. Pays on noisy scans (signal-to-noise below about 5) where a
//    median blurs the thin necks between grains; about 50x slower than the median.
#pragma once

#include <cstdint>

#include "idem/core/array3.hpp"

namespace idem::image {

// ksize: 3 or 5.
void median_filter_slices(Array3<std::uint16_t>& image, int ksize);

// h: filter strength in intensity units (larger removes more noise and more detail).
void nlmeans_filter_slices(Array3<std::uint16_t>& image, double h);

// A robust estimate of the standard deviation of white noise in intensity units: the median
// absolute difference of x-neighbours, times 1.4826 / sqrt(2) (Gaussian consistency), over
// every fourth slice. Edges between phases are a small fraction of the pairs and barely move
// the median.
double estimate_noise_sigma(const Array3<std::uint16_t>& image);

}  // namespace idem::image
