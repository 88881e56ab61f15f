// A synthetic X-ray CT scan of a sand pack, with its ground truth, for tests and the demo.
//
// Grains are Gaussian random spheres (Muinonen 1998): the log-radius is a real spherical-
// harmonic series of degrees 2..L with random coefficients of variance C_l ∝ l^(-ν), applied
// to a random triaxial ellipsoid and scaled to the grain's equal-volume radius, then turned to
// a random orientation. The equal-volume spheres are packed densely in the box by growth and
// pairwise relaxation, allowing a small overlap so that grains touch; a voxel belongs to the
// grain for which |x - c| / r(direction) is smallest (and below 1), which turns the overlaps
// into flat contact faces, as between real grains.
//
// The image is formed as a scanner would: sub-voxel sampling (partial volume), a Gaussian
// point-spread blur, a slow linear intensity drift along z and a radial beam-hardening cupping,
// white Gaussian noise, and 16-bit quantisation. Same seed and settings give identical files,
// whatever the thread count: every random number comes from idem::Rng or a counter-based hash.
//
// For scans like real ones (issue 17) the pack can hold, besides the solid grains:
// - a wide size distribution: the log-normal diameter truncated to [min_diameter, max_diameter]
//   by redrawing;
// - shells (shelly carbonate sands): a grain hollowed to a wall of shell_thickness x R (R its
//   equal-volume radius), cut by a random plane at (1 - 2 shell_opening) R from its centre, which
//   removes about shell_opening of the shell (0.5: a half shell, a thin curved fragment);
// - intragranular pores: Poisson(pores_per_grain) spherical voids inside each solid grain;
// - dust: dust_count tiny irregular fragments, packed with the grains.
// Cavities, cut-away parts and pores are pore space (label 0, pore intensity). Each of these
// features draws from its own seeded stream (a hash of the seed and a per-feature constant, per
// grain where it is per grain), so with them off the output is bit for bit what it was before,
// and with them on it still does not depend on the thread count. Every length is in metres in
// the options and in voxels inside, so any voxel size works (0.1 um to 1 mm alike).
//
// Speed without changing a bit: the packing relaxes only the pairs of a Verlet list found on a
// cell grid, in the order of the all-pairs double loop (every pair left out would do nothing), and
// the voxel loop skips the sub-samples that cell bounds of r(θ, φ) prove outside a grain and sets
// without evaluating r those surely inside the only grain that reaches them.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "idem/core/array3.hpp"
#include "idem/io/config.hpp"
#include "idem/io/options.hpp"
#include "idem/io/labels_file.hpp"

namespace idem::io {
class Context;
}

namespace idem::image {

struct SyntheticCtOptions {
  long seed = 1;                         // random seed
  std::array<int, 3> size = {128, 128, 128};  // voxels along x, y, z
  double voxel_size = 40.0e-6;           // m
  int grain_count = 200;                 // grains placed
  double mean_diameter = 0.88e-3;        // m, equal-volume sphere diameter (median)
  double diameter_spread = 0.10;         // standard deviation of ln(d)
  double elongation = 0.78;              // mean b/a of the base ellipsoid
  double flatness = 0.82;                // mean c/b of the base ellipsoid
  double axis_ratio_spread = 0.06;       // standard deviation of b/a and c/b
  double roughness = 0.11;               // standard deviation of the log-radius perturbation
  double spectral_exponent = 2.8;        // ν in C_l ∝ l^(-ν)
  int max_degree = 10;                   // L, highest spherical-harmonic degree
  double contact_overlap = 0.05;         // packing overlap allowed, fraction of the radius sum
  // Imaging, as fractions of the 16-bit range.
  double pore_level = 0.22;              // mean pore intensity
  double solid_level = 0.66;             // mean grain intensity
  double grain_level_spread = 0.02;      // relative grain-to-grain intensity variation
  double blur = 0.8;                     // voxels, standard deviation of the point-spread function
  double noise = 0.035;                  // standard deviation of the white noise
  double drift = 0.05;                   // relative intensity change from the first to the last slice
  double cupping = 0.04;                 // relative intensity dip at the rotation axis
  int supersampling = 2;                 // sub-samples per voxel edge for partial volume
  // Size distribution truncation: diameters outside [min, max] are redrawn (0: no bound).
  double min_diameter = 0;               // m, smallest grain diameter (0: none)
  double max_diameter = 0;               // m, largest grain diameter (0: none)
  // Shells: hollow grains, open or closed.
  double shell_fraction = 0;             // fraction of the grains that are hollow shells
  double shell_thickness = 0.25;         // shell wall, fraction of the grain's equal-volume radius
  double shell_opening = 0;              // fraction of the shell cut away by a random plane (0: closed)
  // Intragranular pores: spherical voids inside the solid grains (not in shells or dust).
  double pores_per_grain = 0;            // mean number of pores per grain (Poisson)
  double pore_radius = 0.1;              // median pore radius, fraction of the grain's equal-volume radius
  double pore_radius_spread = 0.3;       // standard deviation of ln(pore radius)
  // Dust: small irregular fragments packed with the grains, log-uniform diameters.
  int dust_count = 0;                    // dust fragments added to the grain_count grains
  double dust_min_diameter = 80e-6;      // m, smallest dust equal-volume diameter
  double dust_max_diameter = 160e-6;     // m, largest dust equal-volume diameter

  // The keys of `synth_ct`, their ranges and the rules between them (options.hpp).
  static const config::OptionTable<SyntheticCtOptions>& options();
  void read(config::Section& root);
  // ConfigError "synth_ct.KEY: ..." unless every value is usable (generate_synthetic_ct checks).
  void check() const;
};

// What a label is: written as /grains/kind in truth.h5.
enum class GrainKind : std::int32_t { kGrain = 0, kShell = 1, kDust = 2 };

struct SyntheticGrain {
  std::uint32_t id = 0;
  GrainKind kind = GrainKind::kGrain;
  std::array<double, 3> centre{};      // m (x, y, z)
  double diameter = 0;                 // m, nominal equal-volume diameter (a shell's outer surface)
  std::array<double, 3> axis_ratios{}; // a, b, c of the base ellipsoid (abc = 1)
  std::array<double, 4> orientation{}; // quaternion w, x, y, z (body to lab)
  int pores = 0;                       // intragranular pores placed in it
  double pore_volume = 0;              // m^3, their nominal volume (spheres)
};

struct SyntheticCt {
  Array3<std::uint16_t> image;  // [z][y][x]
  io::LabelVolume truth;
  std::vector<SyntheticGrain> grains;
  double solid_fraction = 0;     // of the truth labels
  double mean_coordination = 0;  // distinct touching neighbours per grain (face adjacency)
  int touching_grains = 0;       // grains that touch at least one other
  double max_packing_overlap = 0;  // residual overlap after relaxation, fraction of the radius sum
  // Of the labels present: how many of each kind, and the pores in them.
  int grain_count = 0;
  int shell_count = 0;
  int dust_count = 0;
  int pore_count = 0;
  double pore_volume = 0;  // m^3, nominal volume of the pores in the labels present
};

// ConfigError for options out of range (SyntheticCtOptions::check).
SyntheticCt generate_synthetic_ct(const SyntheticCtOptions& options);

// The synth-ct tool: writes OUT/slices/slice_NNNN.tif, OUT/truth.h5 and OUT/synth_ct.yaml.
void run_synth_ct(const SyntheticCtOptions& options, io::Context& context);

}  // namespace idem::image
