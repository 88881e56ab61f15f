// The collapse sweep over MPI ranks (issue 8): `mpirun -n N sweep …` runs the dry and wet
// collapses of M01 … M20 (or the members asked for), each rank taking whole runs, and then
// analyze over all of them on rank 0: the same files, by the same code, as the serial pipeline
// (pipelines/Makefile's dry-sweep and wet-sweep):
//
//   OUT/runs/Mxx_dry.h5   simulate -c CONFIG… ASSEMBLIES/Mxx.h5 --set simulate.end_time=E
//   OUT/runs/Mxx_wet.h5   the same with -c WET_CONFIG after the others
//   OUT/results/          analyze -c CONFIG… (the dry runs, then the wet ones)
//
// Every run is one simulate, in-process, on one rank, with the sweep's --threads: nothing is
// decomposed, so a run's bits do not depend on which rank ran it or on how many there are
// (tests/cli/sweep_mpi.sh compares them with serial runs dataset by dataset). Ranks and hosts
// come from mpirun (-n, --hostfile); a plain `sweep …` without mpirun is one rank.
//
// Which rank takes which run is decided before any starts, identically on every rank, without
// messages: longest processing time first (Graham 1969) on a cost estimate per run (a wet run
// costs `wet_cost` dry ones; within a condition the members are taken alike), so that a rank
// that drew a wet run is not also given most of the dry ones. A run whose output already exists
// is kept and left out of the assignment (rank 0 looks and tells the others), so a sweep stopped
// midway resumes where it stopped over every rank (--force reruns them), and a run
// that fails does not stop the others: the sweep reports every failure and exits with the worst
// code. analyze runs only when every run is there.
//
// A grid (--grid KEY=[V1,V2,…], repeatable, or the map sweep.grid of KEY: [V1, V2, …]) crosses
// any settings with the members and conditions: every combination of one value per key is
// given to its runs as --set KEY=V, after every -c file and --set (and after --end-time), and
// its runs go to a folder of their own, OUT/KEY=V/KEY=V/runs/Mxx_{dry,wet}.h5 (each KEY by its
// last component unless two keys share it; characters other than letters, digits, . - + _ become
// _). analyze then takes every run of every combination into OUT/results with analyze.keys set
// to the grid's keys: runout.csv, fit.csv and dry_vs_wet.csv get a column per key and one fit
// per condition and combination. Before any run starts, every combination's configuration is
// read as its runs will read it, so a misspelt key, a value out of range or a setting that would
// not act on a condition (coupling.* on dry runs) is refused at once, naming the key.
#pragma once

#include <string>
#include <vector>

#include "idem/io/config.hpp"
#include "idem/io/options.hpp"

namespace idem::io {
class Context;
}

namespace idem::sweep {

// One key of the grid and the values it takes (YAML scalars, as written).
struct GridAxis {
  std::string key;
  std::vector<std::string> values;
};

struct SweepOptions {
  std::string assemblies;                       // folder of Mxx.h5 (assemble-column's output)
  std::vector<int> morphologies;                // members; empty: 1 … 20
  std::vector<std::string> conditions{"dry", "wet"};
  double end_time = 0.45;                       // s, simulate.end_time of every run
  std::string wet_config;                       // merged after the -c files for the wet runs
  bool analyze = true;                          // analyze on rank 0 at the end
  bool force = false;                           // rerun runs whose output exists
  double wet_cost = 6;                          // a wet run's cost in dry runs (the assignment)
  double checkpoint_interval = 10;              // min between each run's checkpoints; 0: none
  std::vector<GridAxis> grid;                   // sweep.grid and --grid, in the order given

  // Adds "KEY=[V1,V2,...]" (or "KEY=V") to the grid; ConfigError naming `source` when it is not
  // of that form or KEY is already in the grid.
  void add_grid(const std::string& assignment, const std::string& source);

  // The keys of `sweep`, their ranges and rules (options.hpp).
  static const config::OptionTable<SweepOptions>& options();
  // Reads root.sweep; ConfigError naming the key.
  void read(config::Section& root);
  // ConfigError "sweep.KEY: ..." unless every value is usable (run_sweep checks).
  void check() const;
};

// One combination of the grid: a value per key.
struct Combination {
  std::string folder;             // "global_damping=0/safety=0.25" ("" without a grid)
  std::vector<std::string> sets;  // "scene.material.global_damping=0", … (the grid's order)
};
// Every combination, the last key varying fastest; one empty combination without a grid.
std::vector<Combination> combinations(const std::vector<GridAxis>& grid);

// One run of the sweep.
struct Task {
  std::string id;         // "M03"
  std::string condition;  // "dry" | "wet"
  std::string input;      // ASSEMBLIES/M03.h5
  std::string output;     // OUT/runs/M03_dry.h5 (a grid: OUT/KEY=V/…/runs/M03_dry.h5)
  std::size_t combination = 0;  // index into combinations(options.grid)
  double cost = 1;        // relative (the assignment's estimate)
};

// The runs: per combination, dry ones first then wet ones, members ascending (analyze's input
// order).
std::vector<Task> plan(const SweepOptions& options, const std::string& out_dir);
// The task indices each of `ranks` ranks takes: longest first to the least loaded rank (ties to
// the lower rank), each rank's list in the order it will run them.
std::vector<std::vector<std::size_t>> assign(const std::vector<Task>& tasks, int ranks);

void run_sweep(const SweepOptions& options, io::Context& ctx);

}  // namespace idem::sweep
