// Histogram thresholds (Otsu 1979; target porosity) and 3D hole filling; see threshold.hpp.
#include "idem/image/threshold.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <cmath>
#include <deque>
#include <numeric>

#include "neighbourhood.hpp"

namespace idem::image {

std::vector<std::uint64_t> histogram16(const Array3<std::uint16_t>& image) {
  using Hist = std::vector<std::uint64_t>;
  const std::size_t plane = image.ny() * image.nx();
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, image.nz()), Hist(65536, 0),
      [&](const tbb::blocked_range<std::size_t>& r, Hist h) {
        for (std::size_t z = r.begin(); z < r.end(); ++z) {
          const std::uint16_t* s = image.slice(z);
          for (std::size_t i = 0; i < plane; ++i) ++h[s[i]];
        }
        return h;
      },
      [](Hist a, const Hist& b) {
        for (std::size_t i = 0; i < a.size(); ++i) a[i] += b[i];
        return a;
      });
}

int otsu_threshold(const std::vector<std::uint64_t>& h) {
  const int n = static_cast<int>(h.size());
  double total = 0, total_sum = 0;
  for (int i = 0; i < n; ++i) {
    total += static_cast<double>(h[i]);
    total_sum += static_cast<double>(i) * static_cast<double>(h[i]);
  }
  if (total <= 0) return -1;
  // Between-class variance (up to the constant factor 1/total^2), written so that bins with no
  // counts leave every term bit-for-bit unchanged: a plateau of the criterion over empty bins is
  // then an exact tie, and its middle can be found by equality.
  double w0 = 0, s0 = 0, best = -1;
  int best_lo = -1, best_hi = -1;
  for (int t = 0; t + 1 < n; ++t) {
    w0 += static_cast<double>(h[t]);
    s0 += static_cast<double>(t) * static_cast<double>(h[t]);
    const double w1 = total - w0;
    if (w0 <= 0 || w1 <= 0) continue;
    const double diff = s0 / w0 - (total_sum - s0) / w1;
    const double between = w0 * w1 * diff * diff;
    if (between > best) {
      best = between;
      best_lo = best_hi = t;
    } else if (between == best && best_hi == t - 1) {
      best_hi = t;
    }
  }
  if (best_lo < 0) return -1;
  return best_lo + (best_hi - best_lo) / 2;
}

double pore_fraction(const std::vector<std::uint64_t>& h, int t) {
  std::uint64_t below = 0, total = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    total += h[i];
    if (static_cast<long>(i) <= t) below += h[i];
  }
  return total ? static_cast<double>(below) / static_cast<double>(total) : 0.0;
}

int porosity_threshold(const std::vector<std::uint64_t>& h, double target) {
  const std::uint64_t total = std::accumulate(h.begin(), h.end(), std::uint64_t(0));
  if (total == 0) return -1;
  const double goal = target * static_cast<double>(total);
  // cum(t) is the pore count at threshold t; t = -1 gives 0.
  double best_err = goal;  // t = -1
  int best_t = -1;
  std::uint64_t cum = 0;
  for (int t = 0; t < static_cast<int>(h.size()); ++t) {
    cum += h[t];
    const double err = std::abs(static_cast<double>(cum) - goal);
    if (err < best_err) {
      best_err = err;
      best_t = t;
    }
    if (static_cast<double>(cum) >= goal) break;  // later t only move further away
  }
  return best_t;
}

Array3<std::uint8_t> binarise(const Array3<std::uint16_t>& image, int t) {
  Array3<std::uint8_t> mask(image.nz(), image.ny(), image.nx());
  const std::size_t plane = image.ny() * image.nx();
  tbb::parallel_for(std::size_t(0), image.nz(), [&](std::size_t z) {
    const std::uint16_t* s = image.slice(z);
    std::uint8_t* m = mask.slice(z);
    for (std::size_t i = 0; i < plane; ++i) m[i] = static_cast<int>(s[i]) > t ? 1 : 0;
  });
  return mask;
}

std::uint64_t fill_holes(Array3<std::uint8_t>& mask, int solid_connectivity) {
  const std::size_t nz = mask.nz(), ny = mask.ny(), nx = mask.nx();
  if (mask.empty()) return 0;
  const detail::Neighbourhood nb(solid_connectivity == 6 ? 26 : 6, nz, ny, nx);
  constexpr std::uint8_t kReached = 2;  // pore connected to a face
  std::uint8_t* m = mask.data();
  // A FIFO of voxel indices; std::deque releases its blocks as the front advances, so memory
  // follows the flood front rather than the whole pore space.
  std::deque<std::size_t> queue;
  for (std::size_t z = 0; z < nz; ++z)
    for (std::size_t y = 0; y < ny; ++y)
      for (std::size_t x = 0; x < nx; ++x) {
        if (!nb.on_border(z, y, x)) {
          x = nx - 2;  // skip the interior of this row
          continue;
        }
        const std::size_t i = mask.index(z, y, x);
        if (m[i] == 0) {
          m[i] = kReached;
          queue.push_back(i);
        }
      }
  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    nb.visit(i, [&](std::size_t j) {
      if (m[j] == 0) {
        m[j] = kReached;
        queue.push_back(j);
      }
    });
  }
  std::uint64_t filled = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (m[i] == 0) {
      m[i] = 1;
      ++filled;
    } else if (m[i] == kReached) {
      m[i] = 0;
    }
  }
  return filled;
}

}  // namespace idem::image
