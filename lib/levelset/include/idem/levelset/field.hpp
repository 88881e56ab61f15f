// A read-only view of a scalar field sampled on a regular grid of nodes, possibly with a
// different spacing per axis: the voxel grid of a CT crop (lab frame, anisotropic voxels) and
// levelset::Grid (body frame, isotropic) both look like this to the mass-property, curvature and
// resampling code. Node (i, j, k) sits at origin + (i·hx, j·hy, k·hz); values are [k][j][i].
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>

#include "idem/core/array3.hpp"
#include "idem/levelset/grid.hpp"

namespace idem::levelset {

struct SampledField {
  const float* values = nullptr;
  std::array<int, 3> dims{0, 0, 0};                   // nodes along x, y, z
  Eigen::Vector3d spacing = Eigen::Vector3d::Ones();  // m, along x, y, z
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();   // m, position of node (0, 0, 0)

  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * dims[1] + j) * dims[0] + i;
  }
  float at(int i, int j, int k) const { return values[index(i, j, k)]; }
  Eigen::Vector3d node(int i, int j, int k) const {
    return origin + Eigen::Vector3d(i * spacing.x(), j * spacing.y(), k * spacing.z());
  }
  std::size_t size() const { return static_cast<std::size_t>(dims[0]) * dims[1] * dims[2]; }
  double min_spacing() const { return spacing.minCoeff(); }
  double max_spacing() const { return spacing.maxCoeff(); }
};

SampledField field_of(const Grid& grid);
// A [z][y][x] array with spacing_zyx = {dz, dy, dx}; origin = position of voxel (0, 0, 0) (x, y, z).
SampledField field_of(const Array3<float>& values, const std::array<double, 3>& spacing_zyx,
                      const Eigen::Vector3d& origin);

// φ at p by trilinear interpolation; outside the box, φ at the nearest point of the box plus the
// distance to it (as levelset::Grid::value).
double trilinear(const SampledField& f, const Eigen::Vector3d& p);

// Central-difference gradient (1/m·unit) and Hessian at node (i, j, k); at the border the
// neighbour index is clamped (one-sided there).
void node_derivatives(const SampledField& f, int i, int j, int k, Eigen::Vector3d& gradient,
                      Eigen::Matrix3d* hessian);

// Gradient and Hessian at p: the trilinear blend of the node derivatives of the surrounding cell.
void derivatives_at(const SampledField& f, const Eigen::Vector3d& p, Eigen::Vector3d& gradient,
                    Eigen::Matrix3d& hessian);

// Sum of the principal curvatures of the level surface through a point with this gradient and
// Hessian: κ1 + κ2 = div(∇φ/|∇φ|) = (|∇φ|² tr H − ∇φᵀ H ∇φ) / |∇φ|³ (positive where convex).
double curvature_sum(const Eigen::Vector3d& gradient, const Eigen::Matrix3d& hessian);

// Principal curvatures κ1 ≥ κ2 (1/m, positive where convex) of the level surface: eigenvalues of
// the shape operator P H P / |∇φ| in the tangent plane (P = I − n nᵀ).
Eigen::Vector2d principal_curvatures(const Eigen::Vector3d& gradient, const Eigen::Matrix3d& hessian);

}  // namespace idem::levelset
