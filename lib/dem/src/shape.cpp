#include "idem/dem/shape.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"

namespace idem::dem {

void Shape::finalize() {
  if (nodes.empty()) throw SchemaError(cat("shape '", name, "' has no surface nodes"));
  if (phi.empty()) throw SchemaError(cat("shape '", name, "' has no level set"));
  if (!(volume > 0)) throw SchemaError(cat("shape '", name, "' has volume ", volume, " (must be > 0)"));
  if (!(inertia_per_density.minCoeff() > 0))
    throw SchemaError(cat("shape '", name, "' has non-positive principal inertia"));
  if (node_area.empty()) {
    // Without areas from the surface, share an area estimate equally among the nodes.
    const double d = equivalent_diameter > 0 ? equivalent_diameter : std::cbrt(6 * volume / M_PI);
    node_area.assign(nodes.size(), M_PI * d * d / static_cast<double>(nodes.size()));
  }
  if (node_area.size() != nodes.size())
    throw SchemaError(cat("shape '", name, "' has ", node_area.size(), " node areas for ", nodes.size(), " nodes"));
  // The solid may reach slightly beyond its outermost node between nodes: half a grid spacing
  // more covers it.
  bounding_radius_ = 0;
  for (const auto& p : nodes) bounding_radius_ = std::max(bounding_radius_, p.norm());
  bounding_radius_ += 0.5 * phi.spacing();
  grid_centre_ = 0.5 * (phi.lower() + phi.upper());
  grid_radius_ = 0.5 * (phi.upper() - phi.lower()).norm();
  // Bins of about two node spacings: a contact region touches a few of them.
  bins_ = std::clamp(static_cast<int>(std::cbrt(static_cast<double>(nodes.size()) / 2.0)), 1, 12);
  const double size = 2 * bounding_radius_ / bins_;
  inv_bin_size_ = 1.0 / size;
  auto bin_index = [&](const Eigen::Vector3d& p) {
    int b[3];
    for (int k = 0; k < 3; ++k) b[k] = std::clamp(bin_of(p[k]), 0, bins_ - 1);
    return (b[2] * bins_ + b[1]) * bins_ + b[0];
  };
  std::vector<int> order(nodes.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<int> key(nodes.size());
  for (size_t i = 0; i < nodes.size(); ++i) key[i] = bin_index(nodes[i]);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
  std::vector<Eigen::Vector3d> sorted(nodes.size());
  std::vector<double> sorted_area(nodes.size());
  for (size_t i = 0; i < order.size(); ++i) {
    sorted[i] = nodes[order[i]];
    sorted_area[i] = node_area[order[i]];
  }
  nodes.swap(sorted);
  node_area.swap(sorted_area);
  bin_start_.assign(static_cast<size_t>(bins_) * bins_ * bins_ + 1, 0);
  for (size_t i = 0; i < nodes.size(); ++i) ++bin_start_[key[order[i]] + 1];
  for (size_t b = 1; b < bin_start_.size(); ++b) bin_start_[b] += bin_start_[b - 1];
}

}  // namespace idem::dem
