// Shapes with exact level sets for DEM tests: the signed distance of a sphere or a box sampled
// on a grid (as OpenVDB's createLevelSetSphere does), with nodes placed on the exact surface.
#pragma once

#include <cmath>
#include <vector>

#include "idem/dem/shape.hpp"

namespace idem::test {

// Samples φ(x) on a grid of spacing h covering [lo, hi] (body frame).
template <class F>
levelset::Grid sample_grid(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double h, F&& phi) {
  std::array<int, 3> dims;
  for (int k = 0; k < 3; ++k) dims[k] = static_cast<int>(std::ceil((hi[k] - lo[k]) / h)) + 1;
  std::vector<float> v;
  v.reserve(static_cast<size_t>(dims[0]) * dims[1] * dims[2]);
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) v.push_back(static_cast<float>(phi(lo + h * Eigen::Vector3d(i, j, k))));
  return levelset::Grid(lo, h, dims, std::move(v));
}

// A sphere of radius R: grid spacing R/cells_per_radius, `nodes` on a Fibonacci lattice with
// one node exactly at each pole (so that a sphere on a floor rests on a single node).
inline dem::Shape sphere(double R, int nodes, double cells_per_radius = 10) {
  dem::Shape s;
  s.name = "sphere";
  const double h = R / cells_per_radius;
  const Eigen::Vector3d e = Eigen::Vector3d::Constant(R + 3 * h);
  s.phi = sample_grid(-e, e, h, [&](const Eigen::Vector3d& p) { return p.norm() - R; });
  s.nodes.push_back(Eigen::Vector3d(0, 0, -R));
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 1; i < nodes - 1; ++i) {
    const double z = -1.0 + 2.0 * i / (nodes - 1);
    const double r = std::sqrt(1 - z * z);
    s.nodes.push_back(R * Eigen::Vector3d(r * std::cos(golden * i), r * std::sin(golden * i), z));
  }
  s.nodes.push_back(Eigen::Vector3d(0, 0, R));
  s.volume = 4.0 / 3.0 * M_PI * R * R * R;
  s.inertia_per_density = Eigen::Vector3d::Constant(0.4 * s.volume * R * R);
  s.equivalent_diameter = 2 * R;
  s.sphere_radius = R;
  s.finalize();
  return s;
}

// A box with half extents he: exact box SDF, nodes on a grid of spacing `spacing` on each face.
inline dem::Shape box(const Eigen::Vector3d& he, double spacing, double h) {
  dem::Shape s;
  s.name = "box";
  const Eigen::Vector3d e = he + Eigen::Vector3d::Constant(3 * h);
  s.phi = sample_grid(-e, e, h, [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = p.cwiseAbs() - he;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  });
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1}) {
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      const int nu = std::max(1, static_cast<int>(std::round(2 * he[u] / spacing)));
      const int nw = std::max(1, static_cast<int>(std::round(2 * he[w] / spacing)));
      for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nw; ++j) {
          Eigen::Vector3d p;
          p[axis] = sign * he[axis];
          p[u] = -he[u] + (i + 0.5) * 2 * he[u] / nu;
          p[w] = -he[w] + (j + 0.5) * 2 * he[w] / nw;
          s.nodes.push_back(p);
        }
    }
  s.volume = 8 * he.prod();
  s.inertia_per_density = s.volume / 3.0 *
                          Eigen::Vector3d(he.y() * he.y() + he.z() * he.z(), he.x() * he.x() + he.z() * he.z(),
                                          he.x() * he.x() + he.y() * he.y());
  s.equivalent_diameter = std::cbrt(6 * s.volume / M_PI);
  s.finalize();
  return s;
}

}  // namespace idem::test
