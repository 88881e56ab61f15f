#include "idem/levelset/smoothing.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"

namespace idem::levelset {

namespace {

// Normalised Gaussian taps for σ in voxels, truncated at 4σ; a single 1 when σ is negligible.
cv::Mat gaussian_taps(double sigma_voxels) {
  if (sigma_voxels < 1e-3) return cv::Mat::ones(1, 1, CV_32F);
  const int r = std::max(1, static_cast<int>(std::ceil(4.0 * sigma_voxels)));
  cv::Mat k(2 * r + 1, 1, CV_32F);
  double sum = 0;
  for (int i = -r; i <= r; ++i) sum += std::exp(-0.5 * i * i / (sigma_voxels * sigma_voxels));
  for (int i = -r; i <= r; ++i)
    k.at<float>(i + r) = static_cast<float>(std::exp(-0.5 * i * i / (sigma_voxels * sigma_voxels)) / sum);
  return k;
}

}  // namespace

void gaussian_smooth(Array3<float>& phi, const std::array<double, 3>& s, double sigma) {
  if (!(sigma >= 0)) throw ConfigError(cat("smoothing sigma must be >= 0, got ", sigma));
  if (sigma == 0 || phi.empty()) return;
  const int nz = static_cast<int>(phi.nz()), ny = static_cast<int>(phi.ny()), nx = static_cast<int>(phi.nx());
  const cv::Mat kz = gaussian_taps(sigma / s[0]), ky = gaussian_taps(sigma / s[1]), kx = gaussian_taps(sigma / s[2]);
  const cv::Mat one = cv::Mat::ones(1, 1, CV_32F);
  // x and y on each slice.
  if (kx.rows > 1 || ky.rows > 1) {
    cv::Mat out;
    for (int z = 0; z < nz; ++z) {
      cv::Mat slice(ny, nx, CV_32F, phi.slice(z));
      cv::sepFilter2D(slice, out, CV_32F, kx, ky, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
      out.copyTo(slice);
    }
  }
  // z on the volume seen as nz rows of ny·nx values.
  if (kz.rows > 1 && nz > 1) {
    cv::Mat vol(nz, ny * nx, CV_32F, phi.data());
    cv::Mat out;
    cv::sepFilter2D(vol, out, CV_32F, one, kz, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
    out.copyTo(vol);
  }
}

std::array<int, 3> smoothing_padding(const std::array<double, 3>& s, double sigma, double reach) {
  std::array<int, 3> pad{};
  for (int a = 0; a < 3; ++a) {
    const int kernel = sigma / s[a] < 1e-3 ? 0 : std::max(1, static_cast<int>(std::ceil(4.0 * sigma / s[a])));
    pad[a] = kernel + static_cast<int>(std::ceil(reach / s[a])) + 1;
  }
  return pad;
}

}  // namespace idem::levelset
