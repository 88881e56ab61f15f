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
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "idem/core/array3.hpp"
#include "idem/io/config.hpp"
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

  void read(config::Section& root);
};

struct SyntheticGrain {
  std::uint32_t id = 0;
  std::array<double, 3> centre{};      // m (x, y, z)
  double diameter = 0;                 // m, nominal equal-volume diameter
  std::array<double, 3> axis_ratios{}; // a, b, c of the base ellipsoid (abc = 1)
  std::array<double, 4> orientation{}; // quaternion w, x, y, z (body to lab)
};

struct SyntheticCt {
  Array3<std::uint16_t> image;  // [z][y][x]
  io::LabelVolume truth;
  std::vector<SyntheticGrain> grains;
  double solid_fraction = 0;     // of the truth labels
  double mean_coordination = 0;  // distinct touching neighbours per grain (face adjacency)
  int touching_grains = 0;       // grains that touch at least one other
  double max_packing_overlap = 0;  // residual overlap after relaxation, fraction of the radius sum
};

SyntheticCt generate_synthetic_ct(const SyntheticCtOptions& options);

// The synth-ct tool: writes OUT/slices/slice_NNNN.tif, OUT/truth.h5 and OUT/synth_ct.yaml.
void run_synth_ct(const SyntheticCtOptions& options, io::Context& context);

}  // namespace idem::image
