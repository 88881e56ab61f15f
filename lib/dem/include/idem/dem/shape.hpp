// A rigid shape as the DEM sees it: a level set in its body (principal) frame with the centre
// of mass at the origin, surface nodes on its zero level, and its mass properties per unit
// density. Many grains may share one shape.
//
// For contact culling the nodes are sorted into a coarse body-frame bin grid, so that only the
// nodes near a partner are ever transformed and interpolated.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "idem/levelset/grid.hpp"

namespace idem::dem {

class Shape {
 public:
  std::string name;
  levelset::Grid phi;                   // signed distance, m, negative inside (body frame)
  std::vector<Eigen::Vector3d> nodes;   // surface nodes, body frame, m
  std::vector<double> node_area;        // m², each node's share of the surface (traction law)
  double volume = 0;                    // m³
  Eigen::Vector3d inertia_per_density = Eigen::Vector3d::Zero();  // principal moments / ρ, m⁵
  double equivalent_diameter = 0;       // m
  std::optional<double> sphere_radius;  // set when the shape is exactly a sphere (m)

  // Computes the derived data below; call once after filling the fields above. Reorders the
  // nodes (and their areas) by bin. Throws SchemaError when the data are inconsistent.
  void finalize();

  double bounding_radius() const { return bounding_radius_; }  // m, encloses the nodes and the solid
  // Centre and half-diagonal of the level set's box, body frame (used for pair culling).
  const Eigen::Vector3d& grid_centre() const { return grid_centre_; }
  double grid_radius() const { return grid_radius_; }

  // Calls f(node index) for every node that may lie in the box [box_lo, box_hi] (body frame).
  // Conservative: some returned nodes may be outside; none inside is missed. Nodes come in
  // increasing index order.
  // Bins are also skipped when they are farther than `radius` from `centre` (the partner's
  // bounding sphere).
  template <class F>
  void for_nodes_in_box(const Eigen::Vector3d& box_lo, const Eigen::Vector3d& box_hi, const Eigen::Vector3d& centre,
                        double radius, F&& f) const {
    const double size = 1.0 / inv_bin_size_;
    const double reach = radius + 0.5 * std::sqrt(3.0) * size;
    const double reach2 = reach * reach;
    int lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = bin_of(box_lo[k]);
      hi[k] = bin_of(box_hi[k]);
      if (hi[k] < 0 || lo[k] >= bins_ || box_lo[k] > box_hi[k]) return;
      lo[k] = lo[k] < 0 ? 0 : lo[k];
      hi[k] = hi[k] >= bins_ ? bins_ - 1 : hi[k];
    }
    for (int z = lo[2]; z <= hi[2]; ++z) {
      const double cz = (z + 0.5) * size - bounding_radius_ - centre.z();
      for (int y = lo[1]; y <= hi[1]; ++y) {
        const double cy = (y + 0.5) * size - bounding_radius_ - centre.y();
        const double dyz = cy * cy + cz * cz;
        if (dyz > reach2) continue;
        for (int x = lo[0]; x <= hi[0]; ++x) {
          const double cx = (x + 0.5) * size - bounding_radius_ - centre.x();
          if (dyz + cx * cx > reach2) continue;
          const int b = (z * bins_ + y) * bins_ + x;
          for (int i = bin_start_[b]; i < bin_start_[b + 1]; ++i) f(i);
        }
      }
    }
  }
  // Calls f(node index) for every node that may lie below the plane {p : p·n + offset = 0},
  // i.e. with p·n + offset < 0 (body frame, n unit): whole bins above it are skipped.
  template <class F>
  void for_nodes_below(const Eigen::Vector3d& n, double offset, F&& f) const {
    const double reach = 0.5 * std::sqrt(3.0) / inv_bin_size_;  // half a bin's diagonal
    for (int b = 0; b < bins_ * bins_ * bins_; ++b) {
      if (bin_start_[b] == bin_start_[b + 1]) continue;
      const int x = b % bins_, y = (b / bins_) % bins_, z = b / (bins_ * bins_);
      const Eigen::Vector3d c = (Eigen::Vector3d(x, y, z) + Eigen::Vector3d::Constant(0.5)) / inv_bin_size_ -
                                Eigen::Vector3d::Constant(bounding_radius_);
      if (c.dot(n) + offset > reach) continue;
      for (int i = bin_start_[b]; i < bin_start_[b + 1]; ++i) f(i);
    }
  }

 private:
  int bin_of(double coordinate) const {
    const double t = (coordinate + bounding_radius_) * inv_bin_size_;
    return t < 0 ? -1 : static_cast<int>(t);
  }
  double bounding_radius_ = 0;
  Eigen::Vector3d grid_centre_ = Eigen::Vector3d::Zero();
  double grid_radius_ = 0;
  int bins_ = 1;
  double inv_bin_size_ = 1;
  std::vector<int> bin_start_;  // bins_³ + 1 offsets into nodes
};

}  // namespace idem::dem
