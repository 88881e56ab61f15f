// Surface nodes on φ = 0 (paper §2.1 step 2; Kawamoto et al. 2016: a node spacing of about d/10
// represents the morphology), evenly spread over the surface:
//
//  1. dense samples: points drawn uniformly by area on the marching-tetrahedra triangles
//     (idem/levelset/surface.hpp), each projected onto the zero level of the grid's trilinear
//     interpolant by Newton steps x ← x − φ ∇φ/|∇φ|²;
//  2. the node count for a spacing s is N = A / (√3/2 · s²), the density of a hexagonal
//     arrangement with nearest neighbours s apart (A: surface area);
//  3. farthest-point sampling picks N of the dense samples (each next node is the sample farthest
//     from all nodes so far), which spreads them with no clusters;
//  4. repulsion sweeps: each node is pushed away from the nodes closer than 1.3 s with a force
//     (1 − d/1.3s)², moved in its tangent plane and projected back onto φ = 0, which evens out
//     the gaps farthest-point sampling leaves (nearest-neighbour CV from about 0.09 to 0.04 on a
//     sphere; Lloyd's centroidal relaxation was tried and leaves the spacing less even, CV 0.11,
//     since it equalises cell areas, not distances);
//  5. each node's area is the area of the marching-tetrahedra triangles whose centroids are
//     nearest to it (its Voronoi cell on the surface; the areas add up to A), its normal ∇φ/|∇φ|.
//
// Every random draw comes from idem::Rng seeded by the caller (edt-build: the grain id), and the
// loops are sequential, so nodes are identical for a given grid, seed and options.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "idem/levelset/grid.hpp"
#include "idem/levelset/surface.hpp"

namespace idem::levelset {

struct NodeOptions {
  int samples_per_node = 12;   // dense samples drawn per node (≥ 8)
  int relax_iterations = 15;   // repulsion sweeps (0: farthest-point sampling only)
  int newton_steps = 8;        // at most, per projection
  double tolerance = 1e-4;     // |φ| after projection, in grid spacings
};

struct SurfaceNodes {
  std::vector<Eigen::Vector3d> position;  // m, frame of the grid
  std::vector<Eigen::Vector3d> normal;    // outward unit normals
  std::vector<double> area;               // m², sums to the surface area
};

// Moves p onto φ = 0 of `grid` (trilinear) by Newton steps; false if it does not converge to
// |φ| < tolerance·spacing within `steps` (or the gradient vanishes).
bool project_to_surface(const Grid& grid, Eigen::Vector3d& p, int steps = 8, double tolerance = 1e-4);

// `count` points uniformly distributed by area on `triangles`, projected onto φ = 0 (those that
// fail to project are dropped, so slightly fewer may come back).
std::vector<Eigen::Vector3d> sample_surface(const Grid& grid, const std::vector<Triangle>& triangles,
                                            std::size_t count, std::uint64_t seed, const NodeOptions& options = {});

// The node count for spacing s (m) on area A (m²): max(4, round(A / (√3/2 s²))).
std::size_t node_count_for_spacing(double area, double spacing);

// Places `count` nodes among `samples` (a dense uniform sampling of the surface, e.g. from
// sample_surface) as described above; `triangles` (the surface the samples were drawn on) give
// each node its area.
SurfaceNodes place_nodes(const Grid& grid, const std::vector<Eigen::Vector3d>& samples, std::size_t count,
                         const std::vector<Triangle>& triangles, const NodeOptions& options = {});

// Nearest-neighbour distance of each point to the others (m); brute force, for diagnostics/tests.
std::vector<double> nearest_neighbour_distances(const std::vector<Eigen::Vector3d>& points);

}  // namespace idem::levelset
