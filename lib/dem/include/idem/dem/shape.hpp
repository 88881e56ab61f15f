// A rigid shape as the DEM sees it: a level set in its body (principal) frame with the centre
// of mass at the origin, surface nodes on its zero level, and its mass properties per unit
// density. Many grains may share one shape.
//
// For contact culling the nodes are sorted into a coarse body-frame bin grid, so that only the
// nodes near a partner are ever transformed and interpolated (../shared/DESIGN.md §5).
#pragma once

#include <Eigen/Core>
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

  // Calls f(node index) for every node that may lie within `radius` of `centre` (body frame).
  // Conservative: some returned nodes may be farther; none closer is missed.
  template <class F>
  void for_nodes_near(const Eigen::Vector3d& centre, double radius, F&& f) const {
    int lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = bin_of(centre[k] - radius);
      hi[k] = bin_of(centre[k] + radius);
      if (hi[k] < 0 || lo[k] >= bins_) return;
      lo[k] = lo[k] < 0 ? 0 : lo[k];
      hi[k] = hi[k] >= bins_ ? bins_ - 1 : hi[k];
    }
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y) {
        const int b0 = (z * bins_ + y) * bins_ + lo[0], b1 = (z * bins_ + y) * bins_ + hi[0];
        for (int i = bin_start_[b0]; i < bin_start_[b1 + 1]; ++i) f(i);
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
