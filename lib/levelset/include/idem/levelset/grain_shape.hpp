// A grain's shape for the DEM, from a binary mask (paper §2.1): the whole edt-build pipeline for
// one grain, also used in-process for the DEM's scene primitives (sphere, ellipsoid, box).
//
//  0. units and resolution: every step below runs in voxel units (lengths in voxels of the grid
//     it works on, the smallest voxel edge = 1), and the physical scale is applied once to the
//     result (scale_shape), so any voxel size from 0.1 µm to 1 mm gives the same grain in voxel
//     units. A mask more than `max_voxels_per_diameter` voxels across its equivalent diameter is
//     first box-filtered onto cubic voxels that give it that many (a coarse voxel is inside when
//     half its fine voxels are), and its target volume stays the fine mask's: the cost of a grain
//     is then bounded whatever its size, and anisotropic voxels become cubic;
//  1. pad the mask with background so that the band and the smoothing kernel fit;
//  2. exact signed EDT, negative inside, in metres (idem/image/edt.hpp: zero level half a voxel
//     beyond the inside voxel centres; anisotropic voxels);
//  3. Gaussian smoothing of φ, σ = `smoothing` voxels (smoothing.hpp), then (3b) re-distancing:
//     φ replaced by the exact signed distance to its own zero level set (redistance.hpp), since
//     the EDT's half-voxel convention leaves |∇φ| ≈ 0.9 at an oblique surface; isotropic voxels
//     only (for anisotropic ones φ stays the smoothed EDT);
//  4. mass properties on that voxel grid (mass_properties.hpp), principal frame (sorted so that
//     body x is the longest axis, right-handed);
//  5. φ resampled by trilinear interpolation onto an axis-aligned grid in the body frame
//     (isotropic spacing = the smallest voxel edge, covering φ < (band + 1) spacings);
//  6. volume preservation (default): φ is shifted by a constant so that the level set encloses
//     the mask's volume (voxel count × voxel volume). Smoothing moves the surface of a convex part
//     inwards by about σ²κ/2 per principal curvature (−3σ²/R² in the volume of a sphere of
//     radius R: −2.5 % for a 22-voxel grain at σ = 1 voxel); the shift gives that mass back
//     without undoing the smoothing of the shape;
//  7. mass properties again, on the body grid: volume, inertia and the centre of mass, whose
//     small residual offset is folded into the grid origin (so the body origin is the centre of
//     mass of the stored level set) and into the lab centroid;
//  8. surface nodes (nodes.hpp) and morphology (morphology.hpp).
//
// Frames: the mask's voxel (z, y, x) is centred at ((x+½)dx, (y+½)dy, (z+½)dz) (+ mask_origin);
// `centroid` and `orientation` place the body frame there: x_mask = centroid + R x_body.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "idem/core/array3.hpp"
#include "idem/io/options.hpp"
#include "idem/levelset/grid.hpp"
#include "idem/levelset/morphology.hpp"
#include "idem/levelset/nodes.hpp"

namespace idem::levelset {

struct ShapeOptions {
  double smoothing = 1.0;        // Gaussian σ of φ, in voxels (of the smallest voxel edge); 0: none
  bool redistance = true;        // step 3b: φ made a true distance to its zero level (redistance.hpp)
  double node_spacing = 0.1;     // surface node spacing, fraction of the equivalent diameter
  double node_spacing_length = 0;  // m; when > 0 it overrides node_spacing
  double heaviside_width = 1.5;  // ε of the smoothed Heaviside, in grid spacings
  bool second_order_mass = true;  // subtract the O(ε²) smearing bias (mass_properties.hpp)
  bool preserve_volume = true;   // shift φ so that it encloses the mask's volume (step 6)
  double target_volume = 0;      // m³, the volume to preserve; 0: the mask's (voxel count × voxel volume)
  double band = 3.0;             // narrow-band half-width, grid spacings (grid margin, VDB band)
  // Resolution control (step 0): a mask more than this many voxels across its equivalent
  // diameter is first box-filtered onto cubic voxels that give it exactly this many; 0: never.
  double max_voxels_per_diameter = 0;
  // Roundness: curvatures are measured on φ smoothed to σc = curvature_scale · r_in (at least
  // 1.5 voxels), a fixed fraction of the grain, so that the voxel staircase averages out the same
  // way at any resolution (morphology.hpp).
  double curvature_scale = 0.25;
  double corner_margin = 0.05;   // corners: radius below (1 − margin)·r_in (morphology.hpp)
  std::uint64_t seed = 0;        // node sampling seed
  NodeOptions nodes;
  // Every field but seed, with its unit and range (options.hpp); edt_build, the scene's level
  // sets and assemble-column declare their keys for these quantities with the same specs.
  static const config::OptionTable<ShapeOptions>& options();
  // ConfigError "shape.FIELD: value ... is out of range; allowed: ..." unless every value is usable.
  void check() const;
};

struct GrainShape {
  Grid phi;                      // body frame, origin at the centre of mass, m; φ < 0 inside
  SurfaceNodes nodes;            // body frame
  double volume = 0;             // m³
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();           // m, mask (lab) frame
  Eigen::Vector3d principal_inertia = Eigen::Vector3d::Zero();  // m⁵ per unit density, body x, y, z (ascending)
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body -> lab
  Eigen::Vector3d axes = Eigen::Vector3d::Zero();               // m, equivalent-ellipsoid semi-axes a ≥ b ≥ c
  double equivalent_diameter = 0;  // m, (6V/π)^(1/3)
  double node_spacing = 0;         // m, the spacing the nodes were placed for
  double mask_volume = 0;          // m³, voxel count × voxel volume
  double mask_voxels_per_diameter = 0;  // the mask's equivalent diameter in its smallest voxel edges
  double resample_factor = 1;      // coarse voxel edge / smallest mask voxel edge (1: not resampled)
  double volume_shift = 0;         // m, constant added to φ by the volume preservation (> 0 moves the surface in)
  double residual_product_of_inertia = 0;  // max |I_ij| (i ≠ j) / trace I on the body grid (≈ 0)
  Morphology morphology;
  CurvatureSamples curvature;      // build_shape's surface samples and corners (memory only)
};

// The shape scaled by `factor` about the body origin: lengths × f, areas × f², volume × f³,
// inertia × f⁵, curvatures ÷ f; dimensionless measures unchanged.
GrainShape scale_shape(const GrainShape& shape, double factor);

// The shape's surface nodes placed again as step 8 places them, for a spacing of `spacing` (m),
// seeded with `seed`; the level set, mass properties and morphology are kept. For a shape whose
// level set came from another stage (grains.h5, made at edt_build.node_spacing) that is wanted
// at another spacing (assemble.node_spacing). NumericalError if the level set has no surface.
void replace_nodes(GrainShape& shape, double spacing, std::uint64_t seed, const NodeOptions& options = {});

// Equivalent diameter of `voxels` mask voxels of edges s (z, y, x), in units of the smallest edge.
double mask_voxels_per_diameter(std::uint64_t voxels, const std::array<double, 3>& spacing_zyx);

// Builds the shape of the grain marked non-zero in `mask` ([z][y][x], voxels of spacing_zyx m).
// `mask_origin` (m, x y z) shifts the mask frame (edt-build passes the crop's corner). The mask
// may touch its border (it is padded here). NumericalError if it is empty or the pipeline fails.
GrainShape build_shape(const Array3<std::uint8_t>& mask, const std::array<double, 3>& spacing_zyx,
                       const ShapeOptions& options = {}, const Eigen::Vector3d& mask_origin = Eigen::Vector3d::Zero());
// The same with the mask's origin in units of the smallest voxel edge (edt-build passes the
// crop's corner voxel index, so the result does not depend on the voxel size even in its last bit).
GrainShape build_shape_in_voxels(const Array3<std::uint8_t>& mask, const std::array<double, 3>& spacing_zyx,
                                 const ShapeOptions& options, const Eigen::Vector3d& mask_origin_voxels);

// Scene primitives on a grid of `voxels_per_diameter` voxels across the equivalent diameter
// (the sphere's diameter; (6V/π)^(1/3) for the others). The sphere and the box are sampled from
// their exact signed distance, which replaces steps 2-3 (no EDT, no smoothing): they keep their
// nominal surface (a box's flat faces stay where they are, instead of moving out by the volume
// shift that gives back the volume the smoothing took from its edges: 3 % of a 0.3 mm
// half-height at 20 voxels per diameter) and their sharp edges. The ellipsoid, which has no
// closed-form distance, is rasterised (a voxel is inside when its centre is) and run through
// build_shape. Either way the level set is made to enclose the primitive's exact volume
// (target_volume), not that of its raster, so a DEM sphere has the mass of a sphere. `node_spacing` (m) > 0 overrides options.node_spacing. The raster
// is centred on the primitive, so `centroid` is ≈ 0 and the body axes follow the primitive's
// axes sorted longest first: for semi-axes or half-extents given longest first along x, y, z,
// `orientation` is ≈ the identity (up to the sign of two axes).
GrainShape make_sphere(double radius, double voxels_per_diameter = 20, double node_spacing = 0,
                       ShapeOptions options = {});
GrainShape make_ellipsoid(const Eigen::Vector3d& semi_axes, double voxels_per_diameter = 20,
                          double node_spacing = 0, ShapeOptions options = {});
GrainShape make_box(const Eigen::Vector3d& half_extents, double voxels_per_diameter = 20, double node_spacing = 0,
                    ShapeOptions options = {});

// An ellipsoid turned by `rotation` (body axes -> lab) before rasterising: for tests of the
// principal frame. Voxel size `voxel` (m).
Array3<std::uint8_t> rasterize_ellipsoid(const Eigen::Vector3d& semi_axes, const Eigen::Matrix3d& rotation,
                                         double voxel, const Eigen::Vector3d& centre_offset = Eigen::Vector3d::Zero());

}  // namespace idem::levelset
