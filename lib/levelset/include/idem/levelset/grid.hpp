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
    coarse_min_.clear();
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

  // The contact query for a point known to lie inside the box. First the coarse map: the
  // minimum of φ over the nodes of each block of kBlock³ cells (and its far faces), a small table
  // that stays in cache; trilinear values are convex combinations of corner values, so a
  // positive block minimum proves φ > 0 in the whole block and the fine grid is not touched.
  // Then φ itself and, when φ < 0, its gradient. Returns true when φ < 0.
  bool inside_query(const Eigen::Vector3d& p, double& phi, Eigen::Vector3d& gradient) const;

  static constexpr int kBlock = 2;

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double h_ = 1.0;
  double inv_h_ = 1.0;
  std::array<int, 3> dims_{0, 0, 0};
  std::vector<float> values_;
  double band_ = 0.0;
  std::array<int, 3> coarse_dims_{0, 0, 0};
  std::vector<float> coarse_min_;  // [bz][by][bx]: min φ over the block's nodes
  void build_coarse();
};

}  // namespace idem::levelset
