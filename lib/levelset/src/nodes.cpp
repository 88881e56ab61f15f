#include "idem/levelset/nodes.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "idem/core/random.hpp"
#include "cell_index.hpp"

namespace idem::levelset {

using detail::CellIndex;

bool project_to_surface(const Grid& grid, Eigen::Vector3d& p, int steps, double tolerance) {
  const double tol = tolerance * grid.spacing();
  Eigen::Vector3d g;
  for (int s = 0; s <= steps; ++s) {
    const double phi = grid.value_and_gradient(p, g);
    if (std::abs(phi) < tol) return true;
    if (s == steps) break;
    const double g2 = g.squaredNorm();
    if (g2 < 1e-12) return false;
    Eigen::Vector3d step = (phi / g2) * g;
    // Never jump more than a cell: beyond it the trilinear gradient says little.
    const double len = step.norm();
    if (len > grid.spacing()) step *= grid.spacing() / len;
    p -= step;
  }
  return false;
}

std::vector<Eigen::Vector3d> sample_surface(const Grid& grid, const std::vector<Triangle>& triangles, size_t count,
                                            std::uint64_t seed, const NodeOptions& options) {
  std::vector<Eigen::Vector3d> out;
  if (triangles.empty() || count == 0) return out;
  std::vector<double> cdf(triangles.size());
  double sum = 0;
  for (size_t t = 0; t < triangles.size(); ++t) cdf[t] = (sum += triangle_area(triangles[t]));
  Rng rng(seed);
  out.reserve(count);
  for (size_t n = 0; n < count; ++n) {
    const double u = rng.uniform() * sum;
    const size_t t = std::min<size_t>(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin(), triangles.size() - 1);
    const double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
    const Triangle& tr = triangles[t];
    Eigen::Vector3d p = (1 - r1) * tr[0] + r1 * (1 - r2) * tr[1] + r1 * r2 * tr[2];
    if (project_to_surface(grid, p, options.newton_steps, options.tolerance)) out.push_back(p);
  }
  return out;
}

size_t node_count_for_spacing(double area, double spacing) {
  if (!(spacing > 0) || !(area > 0)) return 4;
  const double n = area / (0.5 * std::sqrt(3.0) * spacing * spacing);
  return std::max<size_t>(4, static_cast<size_t>(std::llround(n)));
}

SurfaceNodes place_nodes(const Grid& grid, const std::vector<Eigen::Vector3d>& samples, size_t count,
                         const std::vector<Triangle>& triangles, const NodeOptions& options) {
  const double area = total_area(triangles);
  SurfaceNodes nodes;
  const size_t m = samples.size();
  if (m == 0 || count == 0) return nodes;
  count = std::min(count, m);
  // Farthest-point sampling, starting from sample 0 (itself a random point). Structure of arrays
  // in float; squared distances are kept as their bit patterns, which order non-negative floats
  // like the values, so that the min update and the max search are one vectorised loop.
  std::vector<Eigen::Vector3d>& pos = nodes.position;
  pos.reserve(count);
  std::vector<float> sx(m), sy(m), sz(m);
  std::vector<std::uint32_t> d2(m, 0x7f800000u);  // +inf
  const Eigen::Vector3d c0 = samples[0];
  for (size_t s = 0; s < m; ++s) {
    sx[s] = static_cast<float>(samples[s].x() - c0.x());
    sy[s] = static_cast<float>(samples[s].y() - c0.y());
    sz[s] = static_cast<float>(samples[s].z() - c0.z());
  }
  size_t next = 0;
  for (size_t n = 0; n < count; ++n) {
    pos.push_back(samples[next]);
    const float px = sx[next], py = sy[next], pz = sz[next];
    std::uint32_t* __restrict dd = d2.data();
    const float *__restrict xs = sx.data(), *__restrict ys = sy.data(), *__restrict zs = sz.data();
    std::uint32_t far = 0;
    for (size_t s = 0; s < m; ++s) {
      const float dx = xs[s] - px, dy = ys[s] - py, dz = zs[s] - pz;
      const float v = dx * dx + dy * dy + dz * dz;
      std::uint32_t b;
      std::memcpy(&b, &v, sizeof b);
      const std::uint32_t cur = b < dd[s] ? b : dd[s];
      dd[s] = cur;
      far = cur > far ? cur : far;
    }
    next = static_cast<size_t>(std::find(d2.begin(), d2.end(), far) - d2.begin());
  }
  // Bounding box of the samples (grown by a spacing: nodes move a little) for the cell indexes.
  const double spacing = std::sqrt(area / (0.5 * std::sqrt(3.0) * static_cast<double>(count)));
  Eigen::Vector3d lo = samples[0], hi = samples[0];
  for (const auto& s : samples) {
    lo = lo.cwiseMin(s);
    hi = hi.cwiseMax(s);
  }
  lo.array() -= spacing;
  hi.array() += spacing;
  // Repulsion: each node is pushed away from the nodes closer than r_c = 1.3 s with a force
  // (1 - d/r_c)², moved in its tangent plane and projected back onto φ = 0. All moves of a sweep
  // use the positions before it (the result does not depend on the node order).
  const double rc = 1.3 * spacing, step = 0.8 * spacing, cap = 0.25 * spacing;
  std::vector<Eigen::Vector3d> push(count);
  for (int it = 0; it < options.relax_iterations; ++it) {
    const CellIndex index(pos, lo, hi, rc);
    for (size_t n = 0; n < count; ++n) {
      Eigen::Vector3d f = Eigen::Vector3d::Zero();
      index.for_each_within(pos[n], rc, [&](int j, double dist2) {
        if (static_cast<size_t>(j) == n || dist2 <= 0) return;
        const double d = std::sqrt(dist2), w = 1 - d / rc;
        f += (w * w / d) * (pos[n] - pos[j]);
      });
      push[n] = f;
    }
    for (size_t n = 0; n < count; ++n) {
      Eigen::Vector3d g;
      grid.value_and_gradient(pos[n], g);
      const double gn = g.norm();
      if (gn <= 0) continue;
      const Eigen::Vector3d normal = g / gn;
      Eigen::Vector3d move = step * (push[n] - push[n].dot(normal) * normal);
      const double len = move.norm();
      if (len > cap) move *= cap / len;
      Eigen::Vector3d p = pos[n] + move;
      if (project_to_surface(grid, p, options.newton_steps, options.tolerance)) pos[n] = p;
    }
  }
  // Each node's share of the surface: the triangles whose centroids are nearest to it.
  nodes.area.assign(count, 0.0);
  {
    const CellIndex index(pos, lo, hi, spacing);
    for (const Triangle& t : triangles) nodes.area[index.nearest((t[0] + t[1] + t[2]) / 3.0)] += triangle_area(t);
  }
  nodes.normal.resize(count);
  for (size_t n = 0; n < count; ++n) {
    Eigen::Vector3d g;
    grid.value_and_gradient(pos[n], g);
    const double gn = g.norm();
    nodes.normal[n] = gn > 0 ? Eigen::Vector3d(g / gn) : Eigen::Vector3d::UnitZ();
  }
  return nodes;
}

std::vector<double> nearest_neighbour_distances(const std::vector<Eigen::Vector3d>& points) {
  std::vector<double> d(points.size(), std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < points.size(); ++i)
    for (size_t j = i + 1; j < points.size(); ++j) {
      const double r = (points[i] - points[j]).norm();
      d[i] = std::min(d[i], r);
      d[j] = std::min(d[j], r);
    }
  return d;
}

}  // namespace idem::levelset
