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
// is skipped (a sweep stopped midway resumes where it stopped; --force reruns them), and a run
// that fails does not stop the others: the sweep reports every failure and exits with the worst
// code. analyze runs only when every run is there.
#pragma once

#include <string>
#include <vector>

#include "idem/io/config.hpp"
#include "idem/io/options.hpp"

namespace idem::io {
class Context;
}

namespace idem::sweep {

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

  // The keys of `sweep`, their ranges and rules (options.hpp).
  static const config::OptionTable<SweepOptions>& options();
  // Reads root.sweep; ConfigError naming the key.
  void read(config::Section& root);
  // ConfigError "sweep.KEY: ..." unless every value is usable (run_sweep checks).
  void check() const;
};

// One run of the sweep.
struct Task {
  std::string id;         // "M03"
  std::string condition;  // "dry" | "wet"
  std::string input;      // ASSEMBLIES/M03.h5
  std::string output;     // OUT/runs/M03_dry.h5
  double cost = 1;        // relative (the assignment's estimate)
};

// The runs, dry ones first then wet ones, members ascending (analyze's input order).
std::vector<Task> plan(const SweepOptions& options, const std::string& out_dir);
// The task indices each of `ranks` ranks takes: longest first to the least loaded rank (ties to
// the lower rank), each rank's list in the order it will run them.
std::vector<std::vector<std::size_t>> assign(const std::vector<Task>& tasks, int ranks);

void run_sweep(const SweepOptions& options, io::Context& ctx);

}  // namespace idem::sweep
