// The analyze tool (docs/file-formats.md): runs/*.h5 → RESULTS/
//
//   runout.csv    one row per run: run, morphology, condition, mean_sphericity, mean_roundness,
//                 friction, x_disp, z_disp, runout (lengths in d; definitions in measures.hpp),
//                 then mean_sphericity_wadell, end_time (s), mean_diameter (m), grains,
//                 deposit_grains, detached_grains, moving_grains, ex_max, ez_max (m g d),
//                 t_ex_max, t_ez_max, t_ex_end (√(d/g): how long E_x lasts, measures.hpp), path
//   dry_vs_wet.csv when some morphology has a dry and a wet run of the same length (within 1 %):
//                 morphology, mean_sphericity,
//                 x_disp_dry, x_disp_wet, wet_exceeds_dry (1/0), runout_dry, runout_wet,
//                 t_ex_end_dry, t_ex_end_wet, ex_max_dry, ex_max_wet
//   (analyze.keys: each of these three tables gets one more column per key, named by the key,
//   and fit.csv and dry_vs_wet.csv one row per condition or pair and set of the keys' values)
//   fit.csv       one row per condition present: condition, alpha, beta, r2 (x_disp = β e^{α S},
//                 nonlinear least squares on x_disp, fit.hpp), then runs (points used),
//                 alpha_loglinear, beta_loglinear (the start); NaN with the reason in the log
//                 when a condition has fewer than two runs with x_disp > 0
//   energy.csv    long format: run, condition, morphology, t_star, ex_star, ez_star (t/√(d/g),
//                 E_x/mgd, E_z/mgd); every k-th stored sample of each run, k the smallest step
//                 that keeps at most analyze.energy_rows rows per run, the last sample included
//   trajectories_COND.png, snapshots_COND.png, energy_COND.png (per condition; with analyze.keys
//   per group, COND_KEY-VALUE_…), displacement.png (with the paper's two laws dashed),
//   energy_max.png
//   RUN.xdmf + RUN.paraview.h5  the frames of each run for ParaView (paraview.hpp)
//
// Every file is written under a temporary name and renamed when complete.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "idem/analysis/fit.hpp"
#include "idem/analysis/measures.hpp"
#include "idem/io/config.hpp"
#include "idem/io/options.hpp"
#include "idem/io/h5.hpp"

namespace idem::io {
class Context;
}

namespace idem::analysis {

struct AnalyzeOptions {
  double deposit_gap = 0.5;   // d: largest free gap along x between a grain and the deposit behind it
  double rest_speed = 1e-3;   // m/s: deposit grains faster than this at the last frame count as still moving
  int energy_rows = 1000;     // at most this many rows per run in energy.csv
  std::vector<int> trajectory_morphologies{1, 20};  // runs drawn in the trajectory and snapshot figures
  std::vector<double> snapshot_times;  // s; empty: the paper's times when the runs are long enough
  std::vector<int> energy_morphologies{1, 6, 11, 15, 20};  // energy curves drawn when a condition has > 10 runs
  bool plots = true;          // write the PNG figures
  bool paraview = true;       // write RUN.xdmf + RUN.paraview.h5
  // Configuration keys ("scene.material.global_damping") whose value in each run's file (its
  // `config` attribute) becomes a column of runout.csv, fit.csv and dry_vs_wet.csv, in this
  // order after the others, and splits the runs into groups: one fit, one dry-wet pairing and
  // one series in the figures per condition and set of values (the sweep's --grid gives them).
  // A scene.material key of an assembly run that did not override it reads "assembly" (the
  // assembly's own value acted; runout.csv's friction column gives the friction that did).
  std::vector<std::string> keys;

  // The keys of `analyze` and their ranges (options.hpp).
  static const config::OptionTable<AnalyzeOptions>& options();
  void read(config::Section& root);
  // ConfigError "analyze.KEY: ..." unless every value is usable (analyze() checks).
  void check() const;
  DepositRule deposit_rule() const { return {deposit_gap, rest_speed}; }
};

struct AnalysisResult {
  std::vector<RunSummary> runs;                 // in input order
  std::map<std::string, ExponentialFit> fits;   // per group present (the condition without analyze.keys)
  std::map<std::string, double> spearman_x_disp;  // per group: Spearman of S with x_disp
  std::map<std::string, double> spearman_runout;  // per group: Spearman of S with the runout
  std::vector<std::filesystem::path> files;     // everything written
};

// The whole analysis, in process: reads `runs`, writes into `results` (created). `info` gives the
// root attributes of the HDF5 files written (creator, config, inputs). SchemaError / IoError
// (exit 2) for a file that is not a run or a run without frames, before anything is written;
// ConfigError for options out of range.
AnalysisResult analyze(const std::vector<std::string>& runs, const std::filesystem::path& results,
                       const AnalyzeOptions& options, const h5::FileInfo& info = {});

// The tool: ctx.inputs() → ctx.output().
void run_analyze(const AnalyzeOptions& options, io::Context& ctx);

}  // namespace idem::analysis
