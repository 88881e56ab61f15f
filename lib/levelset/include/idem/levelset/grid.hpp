// A grain's level set at run time: the signed distance φ (m, negative inside) sampled on a
// regular, axis-aligned grid in the grain's body (principal) frame. Node (i, j, k) sits at
// origin + spacing·(i, j, k); values are stored [k][j][i] (x fastest).
//
// Queries use trilinear interpolation (paper §2.2, eqs. 4-5: the overlap is φ_b(x) and the
// normal -∇φ_b/|∇φ_b|). The gradient is that of the trilinear interpolant, continuous inside
// each cell. Storage in files is OpenVDB's narrow band (grains.vdb); this dense form is what
// the contact loop reads, because a dense lookup is several times cheaper than a tree walk.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace idem::levelset {

class Grid {
 public:
  Grid() = default;
  // dims = {nx, ny, nz} nodes; values.size() == nx*ny*nz, [z][y][x]; spacing in m.
  Grid(const Eigen::Vector3d& origin, double spacing, const std::array<int, 3>& dims, std::vector<float> values,
       double band = 0.0);

  const Eigen::Vector3d& origin() const { return origin_; }
  double spacing() const { return h_; }
  const std::array<int, 3>& dims() const { return dims_; }
  // Half-width of the band within which |φ| is a true distance (m); 0 when the whole grid is.
  double band() const { return band_; }
  const std::vector<float>& values() const { return values_; }
  // Moves the values out (the grid is left empty). There is no mutable access: the coarse map
  // must always describe the values, so a changed field becomes a new Grid.
  std::vector<float> release_values() {
    negative_cells_.clear();
    return std::move(values_);
  }
  bool empty() const { return values_.empty(); }

  // Body-frame box covered by the nodes.
  Eigen::Vector3d lower() const { return origin_; }
  Eigen::Vector3d upper() const;
  bool contains(const Eigen::Vector3d& p) const;

  float at(int i, int j, int k) const {
    return values_[(static_cast<size_t>(k) * dims_[1] + j) * dims_[0] + i];
  }
  Eigen::Vector3d node(int i, int j, int k) const { return origin_ + h_ * Eigen::Vector3d(i, j, k); }

  // φ at p by trilinear interpolation. Outside the grid: φ at the nearest grid point plus the
  // distance to it (positive there, so outside points never count as contacts).
  double value(const Eigen::Vector3d& p) const;
  // φ at p and its gradient (of the interpolant; zero outside the grid's box).
  double value_and_gradient(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const;

  // The contact query for a point known to lie inside the box. First the cell mask: one bit per
  // cell, set when any of its eight corners has φ < 0. Trilinear values are convex combinations
  // of the corner values, so a clear bit proves φ ≥ 0 in the whole cell and the fine grid is
  // not touched; the mask (1/256 of the values' size) stays in cache. Then φ itself and, when
  // φ < 0, its gradient. Returns true when φ < 0.
  bool inside_query(const Eigen::Vector3d& p, double& phi, Eigen::Vector3d& gradient) const;

  // inside_query in two halves, so that a caller can prefetch many cells before interpolating
  // any (the fine grid is larger than the caches; its loads are the cost of a contact check).
  // A cell located for point p: offset of its first node, fractions along x, y, z. Trivial (no
  // initialisers), so that a caller's array of them costs nothing to declare; only
  // locate_and_prefetch makes them.
  struct Cell {
    long offset;  // -1: rejected by the coarse map (φ > 0 there; t is then unset)
    double t[3];
  };
  Cell locate_and_prefetch(const Eigen::Vector3d& p) const;
  // φ (and its gradient when φ < 0) in a located cell; true when φ < 0.
  bool interpolate(const Cell& cell, double& phi, Eigen::Vector3d& gradient) const;

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double h_ = 1.0;
  double inv_h_ = 1.0;
  std::array<int, 3> dims_{0, 0, 0};
  std::vector<float> values_;
  double band_ = 0.0;
  std::vector<std::uint64_t> negative_cells_;  // bit (k·(ny−1) + j)·(nx−1) + i: a corner has φ < 0
  void build_mask();
  // Cell index and fraction along one axis, clamped into [0, n-2] x [0, 1].
  static void locate_axis(double g, int n, int& i, double& t) {
    const double hi = n - 1;
    if (g <= 0) {
      i = 0;
      t = 0;
    } else if (g >= hi) {
      i = n - 2;
      t = 1;
    } else {
      i = static_cast<int>(g);
      if (i > n - 2) i = n - 2;
      t = g - i;
    }
  }
  // The cell holding p, clamped into the grid: its indices and the fractions t along x, y, z.
  void locate(const Eigen::Vector3d& p, int& i, int& j, int& k, double* t) const {
    const Eigen::Vector3d g = (p - origin_) * inv_h_;
    locate_axis(g.x(), dims_[0], i, t[0]);
    locate_axis(g.y(), dims_[1], j, t[1]);
    locate_axis(g.z(), dims_[2], k, t[2]);
  }
  long offset_of(int i, int j, int k) const {
    const size_t sy = dims_[0], sz = static_cast<size_t>(dims_[0]) * dims_[1];
    return static_cast<long>(k * sz + j * sy + i);
  }
  // The trilinear blend of the cell whose first node is at `offset` (along x, then y, then z):
  // φ, and its gradient never, when φ < 0, or always. The one copy of the interpolant.
  enum class Gradient { kNever, kWhenInside, kAlways };
  template <Gradient kGradient>
  double blend(long offset, const double* t, Eigen::Vector3d& grad) const;
  // Distance from p to the grid's box (0 inside).
  double outside_distance(const Eigen::Vector3d& p) const { return (p - p.cwiseMax(origin_).cwiseMin(upper())).norm(); }
  bool cell_may_be_inside(int i, int j, int k) const {
    const size_t b = (static_cast<size_t>(k) * (dims_[1] - 1) + j) * (dims_[0] - 1) + i;
    return (negative_cells_[b >> 6] >> (b & 63)) & 1u;
  }
};

// The contact loop's per-node queries, inline: they are called once per node check.

inline Eigen::Vector3d Grid::upper() const {
  return origin_ + h_ * Eigen::Vector3d(dims_[0] - 1, dims_[1] - 1, dims_[2] - 1);
}

template <Grid::Gradient kGradient>
inline double Grid::blend(long offset, const double* t, Eigen::Vector3d& grad) const {
  const size_t sx = 1, sy = dims_[0], sz = static_cast<size_t>(dims_[0]) * dims_[1];
  const float* c = &values_[offset];
  const double tx = t[0], ty = t[1], tz = t[2];
  const double c000 = c[0], c100 = c[sx], c010 = c[sy], c110 = c[sy + sx];
  const double c001 = c[sz], c101 = c[sz + sx], c011 = c[sz + sy], c111 = c[sz + sy + sx];
  const double c00 = c000 + tx * (c100 - c000), c10 = c010 + tx * (c110 - c010);
  const double c01 = c001 + tx * (c101 - c001), c11 = c011 + tx * (c111 - c011);
  const double c0 = c00 + ty * (c10 - c00), c1 = c01 + ty * (c11 - c01);
  const double phi = c0 + tz * (c1 - c0);
  if (kGradient == Gradient::kNever || (kGradient == Gradient::kWhenInside && phi >= 0)) return phi;
  const double dx0 = (c100 - c000) + ty * ((c110 - c010) - (c100 - c000));
  const double dx1 = (c101 - c001) + ty * ((c111 - c011) - (c101 - c001));
  const double dy0 = c10 - c00, dy1 = c11 - c01;
  grad = Eigen::Vector3d(dx0 + tz * (dx1 - dx0), dy0 + tz * (dy1 - dy0), c1 - c0) * inv_h_;
  return phi;
}

inline Grid::Cell Grid::locate_and_prefetch(const Eigen::Vector3d& p) const {
  int i, j, k;
  Cell c;
  locate(p, i, j, k, c.t);
  c.offset = -1;
  if (!cell_may_be_inside(i, j, k)) return c;
  c.offset = offset_of(i, j, k);
  const size_t sy = dims_[0], sz = static_cast<size_t>(dims_[0]) * dims_[1];
  const float* v = &values_[c.offset];
  __builtin_prefetch(v);
  __builtin_prefetch(v + sy);
  __builtin_prefetch(v + sz);
  __builtin_prefetch(v + sz + sy);
  return c;
}

inline bool Grid::interpolate(const Cell& cell, double& phi, Eigen::Vector3d& grad) const {
  phi = blend<Gradient::kWhenInside>(cell.offset, cell.t, grad);
  return !(phi >= 0);  // true for a NaN φ, as the comparison above always gave
}

inline double Grid::value(const Eigen::Vector3d& p) const {
  int i, j, k;
  double t[3];
  locate(p, i, j, k, t);
  Eigen::Vector3d unused;
  double v = blend<Gradient::kNever>(offset_of(i, j, k), t, unused);
  const double outside = outside_distance(p);
  if (outside > 0) v += outside;
  return v;
}

}  // namespace idem::levelset
