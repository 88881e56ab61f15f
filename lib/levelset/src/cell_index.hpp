// Points binned into cubic cells (a counting sort), for neighbour queries at a known scale.
// Internal to lib/levelset (nodes, roundness).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace idem::levelset::detail {

// Points binned into cubic cells (counting sort), for nearest-point queries at a known scale.
class CellIndex {
 public:
  CellIndex(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double cell)
      : pts_(pts), lo_(lo), inv_(1.0 / cell), cell_(cell) {
    for (int a = 0; a < 3; ++a) n_[a] = std::max(1, static_cast<int>(std::floor((hi[a] - lo[a]) * inv_)) + 1);
    start_.assign(static_cast<size_t>(n_[0]) * n_[1] * n_[2] + 1, 0);
    std::vector<int> key(pts.size());
    for (size_t p = 0; p < pts.size(); ++p) ++start_[(key[p] = cell_of(pts[p])) + 1];
    for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    items_.resize(pts.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t p = 0; p < pts.size(); ++p) items_[fill[key[p]]++] = static_cast<int>(p);
  }

  // Calls f(index, squared distance) for every point within r (r <= cell) of q.
  template <class F>
  void for_each_within(const Eigen::Vector3d& q, double r, F&& f) const {
    int c[3];
    for (int a = 0; a < 3; ++a) c[a] = clampi(static_cast<int>(std::floor((q[a] - lo_[a]) * inv_)), n_[a]);
    const double r2 = r * r;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = c[0] + dx, y = c[1] + dy, z = c[2] + dz;
          if (x < 0 || y < 0 || z < 0 || x >= n_[0] || y >= n_[1] || z >= n_[2]) continue;
          const int cell = (z * n_[1] + y) * n_[0] + x;
          for (int s = start_[cell]; s < start_[cell + 1]; ++s) {
            const double d = (pts_[items_[s]] - q).squaredNorm();
            if (d < r2) f(items_[s], d);
          }
        }
  }

  // Index of the point nearest to q (ties: lowest index).
  int nearest(const Eigen::Vector3d& q) const {
    int c[3];
    for (int a = 0; a < 3; ++a) c[a] = clampi(static_cast<int>(std::floor((q[a] - lo_[a]) * inv_)), n_[a]);
    int best = -1;
    double bd = std::numeric_limits<double>::infinity();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = c[0] + dx, y = c[1] + dy, z = c[2] + dz;
          if (x < 0 || y < 0 || z < 0 || x >= n_[0] || y >= n_[1] || z >= n_[2]) continue;
          const int cell = (z * n_[1] + y) * n_[0] + x;
          for (int s = start_[cell]; s < start_[cell + 1]; ++s) {
            const int p = items_[s];
            const double d = (pts_[p] - q).squaredNorm();
            if (d < bd || (d == bd && p < best)) {
              bd = d;
              best = p;
            }
          }
        }
    // A point within one cell of q is certainly among the 27 cells searched; otherwise search all.
    if (best >= 0 && bd <= cell_ * cell_ && inside(q)) return best;
    for (size_t p = 0; p < pts_.size(); ++p) {
      const double d = (pts_[p] - q).squaredNorm();
      if (d < bd) {
        bd = d;
        best = static_cast<int>(p);
      }
    }
    return best;
  }

 private:
  static int clampi(int v, int n) { return v < 0 ? 0 : (v >= n ? n - 1 : v); }
  bool inside(const Eigen::Vector3d& q) const {
    for (int a = 0; a < 3; ++a)
      if (q[a] < lo_[a] || q[a] > lo_[a] + n_[a] * cell_) return false;
    return true;
  }
  int cell_of(const Eigen::Vector3d& p) const {
    int c[3];
    for (int a = 0; a < 3; ++a) c[a] = clampi(static_cast<int>(std::floor((p[a] - lo_[a]) * inv_)), n_[a]);
    return (c[2] * n_[1] + c[1]) * n_[0] + c[0];
  }

  const std::vector<Eigen::Vector3d>& pts_;
  Eigen::Vector3d lo_;
  double inv_, cell_;
  int n_[3];
  std::vector<int> start_, items_;
};


}  // namespace idem::levelset::detail
