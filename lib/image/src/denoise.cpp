// Slice-wise median and non-local-means denoising through OpenCV; see denoise.hpp.
#include "idem/image/denoise.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>
#include <vector>

#include "idem/core/error.hpp"
#include "idem/core/interrupt.hpp"
#include "idem/core/strings.hpp"

namespace idem::image {

namespace {
cv::Mat slice_view(Array3<std::uint16_t>& image, std::size_t z) {
  return cv::Mat(static_cast<int>(image.ny()), static_cast<int>(image.nx()), CV_16UC1, image.slice(z));
}
}  // namespace

void median_filter_slices(Array3<std::uint16_t>& image, int ksize) {
  if (ksize != 3 && ksize != 5)
    throw ConfigError(cat("median size ", ksize, " is not supported for 16-bit slices; use 3 or 5"));
  tbb::parallel_for(std::size_t(0), image.nz(), [&](std::size_t z) {
    check_interrupt();
    cv::Mat s = slice_view(image, z);
    cv::Mat out;
    cv::medianBlur(s, out, ksize);
    out.copyTo(s);
  });
}

void nlmeans_filter_slices(Array3<std::uint16_t>& image, double h) {
  const std::vector<float> strength = {static_cast<float>(h)};
  tbb::parallel_for(std::size_t(0), image.nz(), [&](std::size_t z) {
    check_interrupt();
    cv::Mat s = slice_view(image, z);
    cv::Mat out;
    cv::fastNlMeansDenoising(s, out, strength, 7, 21, cv::NORM_L1);
    out.copyTo(s);
  });
}

double estimate_noise_sigma(const Array3<std::uint16_t>& image) {
  using Hist = std::vector<std::uint64_t>;
  const std::size_t ny = image.ny(), nx = image.nx();
  if (nx < 2) return 0.0;
  const std::size_t slices = (image.nz() + 3) / 4;
  const Hist h = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, slices), Hist(65536, 0),
      [&](const tbb::blocked_range<std::size_t>& r, Hist acc) {
        for (std::size_t k = r.begin(); k < r.end(); ++k) {
          const std::uint16_t* s = image.slice(4 * k);
          for (std::size_t y = 0; y < ny; ++y)
            for (std::size_t x = 0; x + 1 < nx; ++x)
              ++acc[static_cast<std::size_t>(std::abs(int(s[y * nx + x + 1]) - int(s[y * nx + x])))];
        }
        return acc;
      },
      [](Hist a, const Hist& b) {
        for (std::size_t i = 0; i < a.size(); ++i) a[i] += b[i];
        return a;
      });
  std::uint64_t total = 0;
  for (auto c : h) total += c;
  if (total == 0) return 0.0;
  std::uint64_t cum = 0;
  std::size_t median = 0;
  for (; median < h.size(); ++median) {
    cum += h[median];
    if (2 * cum >= total) break;
  }
  return 1.4826 * static_cast<double>(median) / std::sqrt(2.0);
}

}  // namespace idem::image
