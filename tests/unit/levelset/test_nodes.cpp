// Surface nodes: on φ = 0, as many as the spacing asks for, evenly spread (paper §2.1; spacing
// d/10 after Kawamoto et al. 2016).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

#include "idem/levelset/grain_shape.hpp"
#include "idem/levelset/nodes.hpp"

using namespace idem;
using namespace idem::levelset;

namespace {
struct Spread {
  double mean, cv;
};
Spread nn_spread(const std::vector<Eigen::Vector3d>& p) {
  const std::vector<double> d = nearest_neighbour_distances(p);
  const double mean = std::accumulate(d.begin(), d.end(), 0.0) / d.size();
  double var = 0;
  for (double x : d) var += (x - mean) * (x - mean);
  return {mean, std::sqrt(var / d.size()) / mean};
}
}  // namespace

TEST(SurfaceNodes, SphereNodesLieOnTheSurfaceAtTheRequestedSpacing) {
  const double r = 1e-3;
  const GrainShape s = make_sphere(r, 22);  // the sample's grains are about 22 voxels across
  const double h = s.phi.spacing();
  const auto& nodes = s.nodes.position;
  // Count: hexagonal density for spacing d/10 on the level set's area.
  const size_t expected = node_count_for_spacing(s.morphology.surface_area, 0.1 * s.equivalent_diameter);
  EXPECT_EQ(nodes.size(), expected);
  // ... which is about 4πr² / (√3/2 (d/10)²) = 363 for a sphere.
  EXPECT_NEAR(static_cast<double>(nodes.size()), 4 * M_PI * r * r / (0.5 * std::sqrt(3.0) * 0.04 * r * r), 8.0);
  double worst = 0, radial = 0;
  for (const auto& p : nodes) {
    worst = std::max(worst, std::abs(s.phi.value(p)));
    radial = std::max(radial, std::abs(p.norm() - r));
  }
  std::printf("nodes %zu, max |phi| %.2e voxels, max |r - R| %.3f voxels\n", nodes.size(), worst / h, radial / h);
  EXPECT_LT(worst, 1e-3 * h);  // projected to 1e-4 spacings by Newton steps
  // The zero level of a raster's EDT wanders by up to ~0.15 voxel with the normal's direction.
  EXPECT_LT(radial, 0.2 * h);
  // Evenly spread: a random (Poisson) point set has a nearest-neighbour CV of about 0.52 and a
  // hexagonal lattice 0; a sphere cannot be tiled by hexagons (12 defects at least), and the
  // repulsion sweeps bring the CV to about 0.04 (farthest-point sampling alone: 0.09).
  const Spread sp = nn_spread(nodes);
  std::printf("nearest neighbour: mean %.3f d/10, CV %.3f\n", sp.mean / (0.1 * s.equivalent_diameter), sp.cv);
  EXPECT_LT(sp.cv, 0.06);
  // The count is that of a hexagonal arrangement at spacing s; the disorder left makes the
  // nearest neighbour (the closest of about six) somewhat nearer than s.
  EXPECT_GT(sp.mean / (0.1 * s.equivalent_diameter), 0.85);
  EXPECT_LT(sp.mean / (0.1 * s.equivalent_diameter), 1.0);
  // Normals are outward and unit; areas add up to the surface.
  double area = 0;
  for (size_t n = 0; n < nodes.size(); ++n) {
    EXPECT_NEAR(s.nodes.normal[n].norm(), 1.0, 1e-9);
    EXPECT_GT(s.nodes.normal[n].dot(nodes[n].normalized()), 0.99);
    area += s.nodes.area[n];
  }
  EXPECT_NEAR(area / s.morphology.surface_area, 1.0, 1e-9);
}

TEST(SurfaceNodes, BoxNodesAreEvenlySpreadAcrossFacesAndEdges) {
  // Flat faces and tight edges: the nodes still follow φ = 0 and stay evenly spread.
  const GrainShape s = make_box(Eigen::Vector3d(1.0, 0.7, 0.5) * 1e-3, 24);
  const double h = s.phi.spacing();
  double worst = 0;
  for (const auto& p : s.nodes.position) worst = std::max(worst, std::abs(s.phi.value(p)));
  EXPECT_LT(worst, 1e-3 * h);
  const Spread sp = nn_spread(s.nodes.position);
  std::printf("box: nodes %zu, nearest neighbour mean %.3f s, CV %.3f\n", s.nodes.position.size(),
              sp.mean / s.node_spacing, sp.cv);
  EXPECT_LT(sp.cv, 0.08);
}

TEST(SurfaceNodes, SameSeedSameNodesOtherSeedOtherNodes) {
  ShapeOptions o;
  o.seed = 7;
  const GrainShape a = make_sphere(1e-3, 16, 0, o), b = make_sphere(1e-3, 16, 0, o);
  ASSERT_EQ(a.nodes.position.size(), b.nodes.position.size());
  for (size_t n = 0; n < a.nodes.position.size(); ++n) EXPECT_EQ(a.nodes.position[n], b.nodes.position[n]);
  o.seed = 8;
  const GrainShape c = make_sphere(1e-3, 16, 0, o);
  EXPECT_NE(a.nodes.position[0], c.nodes.position[0]);
}

TEST(SurfaceNodes, SpacingSetsTheCount) {
  // Halving the spacing gives four times the nodes (N ∝ A/s²).
  const GrainShape a = make_sphere(1e-3, 20, 0.2e-3), b = make_sphere(1e-3, 20, 0.1e-3);
  EXPECT_NEAR(static_cast<double>(b.nodes.position.size()) / a.nodes.position.size(), 4.0, 0.1);
}
