// A wet run: the grains of a scene or an assembly in a fluid, from t = 0 to simulate.end_time,
// by the coupled step (coupled_step.hpp), written as one H5MD run file (DESIGN.md §3).
//
// Time. The DEM keeps its own step (simulate.time_step, or automatic: simulate.safety of the
// critical step, as in a dry run) and dem::Runner drives it, with its frames, observables and
// self-checks; the fluid advances in steps of k DEM steps, taken at the start of each such
// interval: k = coupling.dem_substeps when given, otherwise the largest whole number of DEM steps
// within the coupled step's stable fluid step at that moment (fluid CFL and diffusion, grain
// Courant number, the grains' response time), at least 1, and shortened to end on end_time. The
// fluid's load on each grain is held through its k DEM steps (eq. 20's F_f,p).
//
// Output: the run file of a dry run (grains, observables, /parameters with condition "wet"),
// plus /fields/fluid/{velocity,pressure,void_fraction} every coupling.fluid_output_interval
// (default: simulate.output_interval) and at the end, /observables/fluid/*, the fluid's
// settings and the coupling's step statistics in /parameters/fluid, and RUN.xdmf beside it so
// that ParaView opens the fluid fields. Written under a temporary name and renamed when complete.
//
// The tank. An assembly's scene.fluid may leave out box (and cells, given
// coupling.cells_per_diameter): the box is then the tank the column's walls make (tank_box).
//
// Checkpoints (simulate.checkpoint_interval > 0, WetCheckpoints): the dry run's checkpoint plus,
// in its group /coupled, the fluid's state, the coupling's memory, the held loads, the fluid
// frames written so far and the loop's counters; a restart from one continues to the same bits
// as a run never stopped (cli.simulate_wet checks it). The checkpoint is removed when the run
// completes.
#pragma once

#include <string>

#include "idem/cfd/options.hpp"
#include "idem/coupling/coupled_step.hpp"
#include "idem/dem/run.hpp"
#include "idem/dem/system.hpp"

namespace idem::io {
class Context;
}

namespace idem::coupling {

struct WetRunSettings {
  dem::TimeSettings time;
  dem::DemSettings dem;
  cfd::FluidOptions fluid;  // complete (box and cells)
  CouplingOptions coupling;
};

struct WetRunSummary {
  dem::RunSummary dem;
  long fluid_steps = 0;
  int fluid_frames = 0;
  double mean_substeps = 0;          // DEM steps per fluid step
  double seconds_coverage = 0, seconds_fluid = 0;  // wall time of those phases (the rest: DEM, output)
  std::array<int, 3> cells{0, 0, 0};
};

// The fluid box of an assembly's column when scene.fluid gives none: along each axis from the
// innermost permanent wall facing +e_a to the innermost facing −e_a (walls with a release time
// do not count: the gate opens at t = 0); x closes at tank_length mean diameters from its lower
// wall, where a permanent DEM wall "tank_end" is added to `system`, and z at tank_headroom
// diameters above the highest grain surface. ConfigError when an axis has no lower wall, or y
// no upper wall (then scene.fluid.box must be given).
void tank_box(cfd::FluidOptions& fluid, dem::System& system, const CouplingOptions& options);

// Where a wet run writes its checkpoints, the resolved configuration they record (a restart with
// other settings is refused), and the checkpoint to restart from (empty: from t = 0).
struct WetCheckpoints {
  std::string path;
  std::string config_text;
  std::string restart;
};

// Runs `system` in the fluid and writes `output` (+ .xdmf) with the root attributes `info` and
// /parameters from `meta` (its condition is set to "wet").
// With `domain` (several MPI ranks; collective): the DEM is decomposed into its blocks
// (dem/domain.hpp) and the fluid into z-slabs (cfd/solver.hpp); before each fluid step every rank
// gathers every grain's state, computes the coverage and the loads alike (coupled_step.hpp), and
// the owners' DEM sub-steps use them; rank 0 writes the run and the checkpoints. The result is
// the serial run's bit for bit (cli.simulate_mpi).
WetRunSummary run_wet(dem::System& system, const WetRunSettings& settings, const std::string& output,
                      const h5::FileInfo& info, dem::RunMetadata meta, const WetCheckpoints& checkpoints = {},
                      dem::Domain* domain = nullptr);

}  // namespace idem::coupling
