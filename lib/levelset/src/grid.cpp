#include "idem/levelset/grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"

namespace idem::levelset {

Grid::Grid(const Eigen::Vector3d& origin, double spacing, const std::array<int, 3>& dims, std::vector<float> values,
           double band)
    : origin_(origin), h_(spacing), inv_h_(1.0 / spacing), dims_(dims), values_(std::move(values)), band_(band) {
  if (!(spacing > 0)) throw SchemaError(cat("level-set grid spacing must be > 0, got ", spacing));
  if (dims[0] < 2 || dims[1] < 2 || dims[2] < 2)
    throw SchemaError(cat("level-set grid needs at least 2 nodes per axis, got ", dims[0], "x", dims[1], "x", dims[2]));
  const size_t n = static_cast<size_t>(dims[0]) * dims[1] * dims[2];
  if (values_.size() != n)
    throw SchemaError(cat("level-set grid has ", values_.size(), " values for ", n, " nodes"));
  build_mask();
}

void Grid::build_mask() {
  const size_t cx = dims_[0] - 1, cy = dims_[1] - 1, cz = dims_[2] - 1;
  negative_cells_.assign((cx * cy * cz + 63) / 64, 0);
  // A node with φ < 0 marks the (up to) eight cells it is a corner of.
  for (int k = 0; k < dims_[2]; ++k)
    for (int j = 0; j < dims_[1]; ++j)
      for (int i = 0; i < dims_[0]; ++i) {
        if (!(at(i, j, k) < 0)) continue;
        for (int dk = -1; dk <= 0; ++dk)
          for (int dj = -1; dj <= 0; ++dj)
            for (int di = -1; di <= 0; ++di) {
              const int ci = i + di, cj = j + dj, ck = k + dk;
              if (ci < 0 || cj < 0 || ck < 0 || ci >= static_cast<int>(cx) || cj >= static_cast<int>(cy) ||
                  ck >= static_cast<int>(cz))
                continue;
              const size_t b = (static_cast<size_t>(ck) * cy + cj) * cx + ci;
              negative_cells_[b >> 6] |= std::uint64_t(1) << (b & 63);
            }
      }
}

bool Grid::contains(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d u = upper();
  return (p.array() >= origin_.array()).all() && (p.array() <= u.array()).all();
}

bool Grid::inside_query(const Eigen::Vector3d& p, double& phi, Eigen::Vector3d& grad) const {
  const Cell cell = locate_and_prefetch(p);
  return cell.offset >= 0 && interpolate(cell, phi, grad);
}

double Grid::value_and_gradient(const Eigen::Vector3d& p, Eigen::Vector3d& grad) const {
  int i, j, k;
  double t[3];
  locate(p, i, j, k, t);
  double v = blend<Gradient::kAlways>(offset_of(i, j, k), t, grad);
  // Outside the box: add the distance to the box (the clamped point is the nearest one).
  const double outside = outside_distance(p);
  if (outside > 0) {
    v += outside;
    grad.setZero();
  }
  return v;
}

}  // namespace idem::levelset
