// assemble-column: the collapse column of the paper (§3) and its M01–M20 morphology series.
//
// Selection (seeded; select_grains). A real scan holds grains from dust to hundreds of voxels
// across, shell fragments and grains cut by the scan's edge; the column takes one size class:
//   1. complete: not cut by the scan's edge (touches_edge == 0), when `complete_grains_only`;
//   2. above the floor: at least `min_voxels` voxels in labels.h5 (dust and debris never count);
//   3. in the band: equivalent diameter d within [band_min, band_max] × d_ref, where d_ref is
//      the median d of the grains that pass 1 and 2 (so dust does not set it; the mean of the
//      two middle ones for an even count).
// The eligible grains, in the order of grains.h5, are shuffled with idem::Rng(seed)
// (Fisher-Yates) and taken in that order; when the column needs more grains than there are,
// the list is reused from its start (each reuse is a separate grain with its own orientation).
// Fewer than `min_distinct` eligible grains: a warning, and the rule is widened one step at a
// time until `min_distinct` pass or nothing is left to widen — the band is dropped ("floor":
// 1 and 2), then the floor ("complete": 1), then the edge ("all": every grain). The step used
// is reported as `rule` ("band" when none was needed). The defaults, 0.67–1.5 × d_ref (±3.7 sd
// of ln d for a sample as narrow as data_samples/sand_ct, sd 0.11) and 500 voxels (about 10
// voxels across), keep every complete grain of that sample (88 of 200; its extremes are 0.76 and
// 1.37 × d_ref, its smallest 2393 voxels): its columns are those of the rule before the band.
//
// A grain that fails (idem::NumericalError from its morph or roundness, in any member) is
// dropped: it is taken out of the shuffled list, the column is filled again from the rest (as if
// the grain had not been eligible) and the scale and the series are recomputed; its id, the member
// and the reason are logged and reported (ColumnReport::skipped; skipped.csv). The failures
// are gathered per grain in a fixed order, so the result is the same on any thread count.
// With `strict` the first failure (in the column's order) is an error naming the grain (exit 3).
// Every eligible grain failing is an error.
//
// Scale: one factor for all grains, so that the mean equivalent diameter of the column's grains
// is `mean_diameter` (shape, and the size distribution, are kept).
//
// Series: member k of `members` has blend t_k = ((k − 1)/(members − 1))^blend_exponent;
// M01 is the grains as imaged (their edt-build level sets, scaled), the others come from
// morph_toward_sphere (morph.hpp): every grain keeps its volume, hence its mass, in every member.
//
// Layout (metres, lab frame; gravity along −z):
//   each grain lies with its principal axes along the lab axes, longest (a) along x, shortest
//   (c) along y, across the side walls, turned by a seeded 180° flip about x, y or z (which keeps
//   its box) so that the column is not made of copies of one pose; the same pose in every member.
//   Cells: `columns` along x, `layers` along z, one along y. The gap between the side walls g (y)
//   is (1 + clearance) × the largest extent along y of any grain in any member, or `channel_gap`
//   mean diameters when given (a ConfigError when that is narrower than the widest grain across:
//   it would not fit), the grains centred between the walls. Row by row from
//   the floor, each row is as tall as (1 + clearance) × its tallest grain, and within a row the
//   grains follow one another from the back wall, each cell (1 + clearance) × the grain's width
//   (extents over every member of the series), so the column is packed as tightly as the grains
//   allow without touching. Grain i is in row i div columns, place i mod columns, the centre
//   of its box at the centre of its cell; the column's width W is that of its widest row.
//   Walls: the floor z = 0 (normal +z), the back x = 0 (normal +x), the two side walls y = 0 and
//   y = g (normals ±y) that keep the flow quasi-two-dimensional, and the gate x = W (normal −x),
//   released at t = 0 (release_time 0), so the column collapses towards +x.
//
// Friction: linear in the member's mean roundness, from friction_irregular at M01 to
// friction_spheres at the last member.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "idem/io/assembly_file.hpp"
#include "idem/io/config.hpp"
#include "idem/io/options.hpp"
#include "idem/io/grains_file.hpp"

namespace idem::io {
class Context;
}

namespace idem::assembly {

struct AssembleOptions {
  long seed = 1;                   // grain selection and orientation seed
  int columns = 6;                 // grains along x
  int layers = 48;                 // grains along z
  double mean_diameter = 0.85e-3;  // m, mean equivalent diameter after scaling
  double clearance = 0.05;         // fraction of the largest bounding diameter added to the cell
  double channel_gap = 0;          // d, the side walls' gap; 0: (1 + clearance) x the widest grain across
  int members = 20;                // M01 … Mxx
  std::vector<int> morphologies;   // members to write (default: all)
  double blend_exponent = 1.0;     // t_k = ((k−1)/(members−1))^p
  bool complete_grains_only = true;  // skip grains cut by the scan's edge
  long min_voxels = 500;           // voxels; smaller grains (dust) are never picked nor set d_ref
  double band_min = 0.67;          // × d_ref, smallest equivalent diameter picked
  double band_max = 1.5;           // × d_ref, largest equivalent diameter picked
  int min_distinct = 20;           // fewer eligible grains than this: widen the rule (above)
  bool strict = false;             // a grain that fails is an error instead of being dropped
  double friction_irregular = 0.5; // μ of M01
  double friction_spheres = 0.25;  // μ of the last member
  double density = 2500;           // kg/m³
  double normal_stiffness = 2000;  // N/m per node
  double poisson_ratio = 0.25;     // k_s = k_n / (2(1+ν))
  double global_damping = 20;      // 1/s (the paper's collapses)
  double smoothing = 1.0;          // voxels, σ for the morphed members' level sets
  double node_spacing = 0.1;       // fraction of the diameter

  // The keys of `assemble`, their ranges and rules (options.hpp).
  static const config::OptionTable<AssembleOptions>& options();
  void read(config::Section& root);
  // ConfigError "assemble.KEY: ..." unless every value is usable (build_series checks).
  void check() const;
};

struct SeriesSummary {
  int member = 0;
  double blend = 0;
  double mean_sphericity = 0, mean_sphericity_wadell = 0, mean_roundness = 0;
  double friction = 0;
  double max_mass_error = 0;  // max over grains of |V_k − V_1| / V_1
};

// The seeded selection (rules above) on a grain table.
struct Selection {
  std::vector<std::size_t> order;  // rows of the table, eligible, in the order they are taken
  std::string rule;                // "band", "floor", "complete" or "all": the step used
  std::size_t grains_in_file = 0;  // rows of the table
  std::size_t complete = 0;        // not cut by the edge (all rows without touches_edge)
  std::size_t above_floor = 0;     // complete (when complete_grains_only) and >= min_voxels
  std::size_t in_band = 0;         // ... and within the band
  double reference_diameter = 0;   // m, d_ref
  double band_lo = 0, band_hi = 0; // m, band_min·d_ref and band_max·d_ref
};
// SchemaError (naming `where`) if the table has no grain.
Selection select_grains(const io::GrainTable& table, const AssembleOptions& options,
                        const std::string& where = "grains.h5");

// The source rows of a column of `count` grains from the eligible rows in their order: grain i
// is order[i mod order.size()] (none when order is empty).
std::vector<std::size_t> column_rows(const std::vector<std::size_t>& order, std::size_t count);

// A grain dropped from the column because it failed.
struct SkippedGrain {
  std::uint32_t id = 0;  // grains.h5 id
  int member = 0;        // the member that failed (1: the roundness reference, blend 0)
  std::string reason;    // the NumericalError's message
};

// What build_series did with the grains file.
struct ColumnReport {
  Selection selection;
  std::size_t distinct_used = 0;  // distinct grains in the column
  std::size_t repeats = 0;        // grains that reuse one already in the column
  double scale = 0;               // the one length factor applied to every grain
  std::vector<SkippedGrain> skipped;  // in the order they were dropped
};

// Builds the members of the series listed in options.morphologies (all by default). Returns one
// Assembly per member, in that order, fills `summary` (one row per member built: 1, the
// requested ones and the last, which set the friction law) and `report`. Only the grains the
// column uses are read from grains.vdb. ConfigError for options out of range.
std::vector<io::Assembly> build_series(const std::string& grains_h5, const AssembleOptions& options,
                                       std::vector<SeriesSummary>* summary = nullptr,
                                       ColumnReport* report = nullptr);

// The tool: reads ctx.inputs()[0], writes OUTPUT/Mxx.h5 (+ .vdb) for each member, a series.csv
// summary (per member; the selection's columns, the same on every row, at the end: see
// series_csv) and skipped.csv (id,member,reason of each grain dropped; the header alone if none).
void run_assemble(const AssembleOptions& options, io::Context& context);

// series.csv's text: one row per member, the columns member, blend, mean_sphericity_krumbein,
// mean_sphericity_wadell, mean_roundness, friction, max_mass_error, then the selection's, the same
// on every row: grains_in_file, complete, above_floor, in_band, rule, band_min_m, band_max_m
// (m, the band), reference_diameter_m (m, d_ref, before scaling), distinct_used, repeats, scale,
// skipped (grains dropped) and skipped_ids (their ids, ';'-separated).
std::string series_csv(const std::vector<SeriesSummary>& summary, const ColumnReport& report);

}  // namespace idem::assembly
