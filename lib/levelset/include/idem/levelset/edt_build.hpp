// The edt-build stage: labels.h5 -> grains.h5 + grains.vdb (paper §2.1). Every labelled grain
// goes through build_shape (grain_shape.hpp): crop, resolution control, exact signed EDT,
// Gaussian smoothing, re-distancing, principal frame, body-frame level set, mass properties from
// the smoothed Heaviside, surface nodes at about d/10, Krumbein and Wadell sphericity, Wadell
// roundness. All of it runs in voxel units; the voxel size is applied once to each result.
//
// Size rules, as in any segmentation of a real scan (applied before any grain is built, on the
// mask's equivalent diameter d = (6·voxels·voxel volume/π)^(1/3)):
//   - fewer than `min_voxels` voxels; d below `min_diameter` (m); d below `min_diameter_relative`
//     × the median d of all labels: skipped (dust, fragments);
//   - cut by the scan's border (a voxel on a face of the volume): flagged in /grains/touches_edge
//     (`border: flag`, the default) or skipped (`border: drop`).
// One grain never loses a run: a grain whose build fails (too thin, no zero level after
// smoothing, a failed re-distancing, ...) is skipped too. Every skipped label is listed in
// grains.h5 /skipped/{id, voxel_count, reason} and counted in the summary line. `strict` makes a
// failed build an error (exit 3) that names the grain instead; the size rules still apply.
//
// Resolution control: a grain more than `max_voxels_per_diameter` voxels across is resampled to
// that many before its level set is built (build_shape step 0), so each grain's cost is bounded.
// The default, 40, comes from bench/edt_resolution.sh (edt_resolution.csv: volume, inertia,
// sphericity and roundness against voxels per diameter on real-like grains, with the time).
//
// Beside grains.h5 the run writes STEM_sizes.csv (one row per label: size, border, built or
// skipped and why) and STEM_sizes.png (the size distribution: counts per size class and the
// grading curve, percent finer by volume), and logs d10, d50 and d90.
//
// Grains are built in parallel (TBB), each from its own crop and with its own random stream
// (seeded by `seed` and the grain id), and gathered in id order, so the files are the same for
// any thread count. A file with no grain left to build is an input error (exit 2). Both outputs
// are written under temporary names and renamed only when both are complete.
#pragma once

#include <cstdint>
#include <string>

#include "idem/io/config.hpp"
#include "idem/io/h5.hpp"
#include "idem/levelset/grain_shape.hpp"

namespace idem::io {
class Context;
}

namespace idem::levelset {

struct EdtBuildOptions {
  double smoothing = 1.0;        // voxels, Gaussian σ of φ
  bool redistance = true;        // φ made a true distance to its zero level (redistance.hpp)
  double node_spacing = 0.1;     // fraction of the equivalent diameter, surface node spacing
  double heaviside_width = 1.5;  // voxels, ε of the smoothed Heaviside for mass properties
  bool second_order_mass = true;  // remove the O(ε²) smearing bias of the Heaviside integrals
  bool preserve_volume = true;   // shift φ so that each grain keeps its voxel volume
  double narrow_band = 3.0;      // voxels, half-width of the band stored in grains.vdb
  long min_voxels = 30;          // grains with fewer voxels are skipped
  double min_diameter = 0;       // m; grains with a smaller equivalent diameter are skipped (0: off)
  double min_diameter_relative = 0;  // of the median equivalent diameter of the labels (0: off)
  std::string border = "flag";   // grains cut by the scan's border: flag (touches_edge) or drop
  bool strict = false;           // a grain that cannot be built fails the run instead of being skipped
  double max_voxels_per_diameter = 40;  // larger grains are resampled to this resolution (0: never)
  int samples_per_node = 12;     // dense surface samples per node
  int relax_iterations = 15;     // node repulsion sweeps
  double curvature_scale = 0.25; // inscribed radii: σ under which curvatures are measured (roundness)
  double corner_margin = 0.05;   // roundness corners: radius below (1 − margin)·r_in
  long seed = 0;                 // node sampling seed (mixed with each grain's id)

  // The keys of `edt_build` (the shape's quantities with ShapeOptions' specs), options.hpp.
  static const config::OptionTable<EdtBuildOptions>& options();
  void read(config::Section& root);
  // ConfigError "edt_build.KEY: ..." unless every value is usable (edt_build() checks its options).
  void check() const;
  // The per-grain shape options for grain `id`.
  ShapeOptions shape_options(std::uint32_t id) const;
};

// Summary of a run, for logs and tests.
struct EdtBuildReport {
  std::size_t grains = 0, skipped = 0, nodes = 0;
  std::size_t skipped_small = 0, skipped_border = 0, failed = 0, resampled = 0;  // skipped = small + border + failed + absent
  double d10 = 0, d50 = 0, d90 = 0;  // m, equivalent diameters of the grains built, by volume fraction finer
  std::string sizes_csv, sizes_png;  // the size-distribution files written
  std::uint64_t label_voxels = 0;  // voxels of the labelled volume
  std::uint64_t grain_voxels = 0;  // voxels of the grains built
  double seconds = 0;              // building (after reading, before writing)
  double mean_sphericity_krumbein = 0, mean_sphericity_wadell = 0, mean_roundness_wadell = 0;
};

// Reads ctx.inputs()[0] (labels.h5), writes ctx.output() (grains.h5) and the .vdb beside it.
EdtBuildReport run_edt_build(const EdtBuildOptions& options, io::Context& ctx);

// The same on explicit paths (in-process use and tests); `info` gives the root attributes.
EdtBuildReport edt_build(const EdtBuildOptions& options, const std::string& labels_path,
                         const std::string& grains_path, const h5::FileInfo& info);

}  // namespace idem::levelset
