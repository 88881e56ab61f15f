// A wet run: the grains of a scene or an assembly in a fluid, from t = 0 to simulate.end_time,
// alternating the fluid half of the coupling (FluidCoupling, coupled_step.hpp) with the DEM
// (dem::Runner). This is the one coupled time loop: the simulate tool, the validations and the
// benchmarks all step it, so what is validated is what ships.
//
// Time. The DEM keeps its own step (simulate.time_step, or automatic: simulate.safety of the
// critical step, as in a dry run), checked against the critical step as in a dry run; the fluid
// advances in steps of k DEM steps, taken at the start of each such interval:
// k = coupling.dem_substeps when given, otherwise the largest whole number of DEM steps within
// the coupled stable step at that moment (fluid CFL and diffusion, grain Courant number, the
// grains' response time; FluidCoupling::stable_time_step), at least 1, and shortened to end on
// end_time (and, for a caller of step(), to its max_fluid_step). The fluid's load on each grain
// is held through its k DEM steps (eq. 20's F_f,p). Each DEM step is dem::Runner's, with its
// self-checks (non-finite state, overlap beyond the band, energy growth with the fluid's work
// counted), frames and observables.
//
// Output (run()): the run file of a dry run (grains, observables, /parameters with condition
// "wet"), plus /fields/fluid/{velocity,pressure,void_fraction} every
// coupling.fluid_output_interval and at the end, /observables/fluid/*, the fluid's settings and
// the coupling's step statistics in /parameters/fluid, and RUN.xdmf beside it so that ParaView
// opens the fluid fields. Written under a temporary name and renamed when complete. Before the
// loop starts, run() estimates the file's size and logs it (output_bytes).
//
// Checkpoints (simulate.checkpoint_interval > 0): taken between coupled steps; the dry run's
// checkpoint plus, in its group /coupled, the fluid's state, the coupling's memory, the held
// loads, the fluid frames written so far and this loop's counters (save/restore below). A
// restart continues to the same bits as a run never stopped (cli.simulate_wet checks it).
//
// Decomposed (a dem::Domain: several MPI ranks; every call collective): the DEM in its blocks
// (dem/domain.hpp) and the fluid in z-slabs (cfd/solver.hpp); before each fluid step every rank
// gathers every grain's state and computes the coverage and the loads alike
// (coupled_step.hpp), and the owners' DEM steps use them; rank 0 writes the run and the
// checkpoints. The result is the serial run's bit for bit (cli.simulate_mpi_wet).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include "idem/cfd/options.hpp"
#include "idem/coupling/coupled_step.hpp"
#include "idem/dem/run.hpp"
#include "idem/dem/system.hpp"

namespace idem::dem {
class Domain;
}
namespace idem::io {
class H5mdWriter;
}
namespace idem::cfd {
class FluidRunWriter;
}

namespace idem::coupling {

struct WetRunSettings {
  dem::TimeSettings time;
  dem::DemSettings dem;
  cfd::FluidOptions fluid;  // complete (box and cells, unless coupling.cells_per_diameter sets them)
  CouplingOptions coupling;
};

// What one coupled step did: its fluid half and the DEM steps after it.
struct CoupledStepInfo : FluidStepInfo {
  int dem_substeps = 0;    // DEM steps taken in it (k)
  double dem_dt = 0;       // s, each of them
  double seconds_dem = 0;  // wall time of the DEM steps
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

// The frames of a series every `interval` from 0 to end_time: those on the grid, and the end
// state when it falls off it.
double output_frames(double end_time, double interval);

// The size of a run's file (bytes, uncompressed and before HDF5's own overhead: an upper
// bound on the data, since the fields are stored compressed): the grain frames every
// output_interval (position, orientation, velocity, angular velocity in double precision) and
// the fluid frames every fluid_interval (velocity, pressure, void fraction per cell), each
// series counted by output_frames. A dry run has no cells, a fluid run no grains.
double run_output_bytes(std::size_t grains, std::size_t cells, double end_time, double output_interval,
                        double fluid_interval);

class CoupledRun final : public dem::CheckpointPart {
 public:
  // `system` in the fluid of `settings` (whose gravity must be the system's). ConfigError and
  // NumericalError as FluidCoupling's and dem::Runner's constructors. `domain`: decomposed over
  // its MPI ranks (collective), or null.
  CoupledRun(dem::System& system, const WetRunSettings& settings, dem::Domain* domain = nullptr);
  ~CoupledRun() override;
  CoupledRun(const CoupledRun&) = delete;
  CoupledRun& operator=(const CoupledRun&) = delete;

  // One coupled step: the fluid through k DEM steps around the grains as they are, then those
  // k DEM steps with its load held (k as in Time above, and at most max_fluid_step / the DEM
  // step, but at least 1). The first call prepares t = 0 (dem::Runner::start). NumericalError
  // from either half, naming the step and the time.
  CoupledStepInfo step(double max_fluid_step = std::numeric_limits<double>::infinity());
  bool done() const { return runner_.done(); }

  // Continues from a checkpoint of a run with the same settings (SchemaError otherwise).
  void restore(const std::string& checkpoint, const std::string& config_text);

  // Steps to end_time with a progress line and checkpoints, writing `output` (+ .xdmf) with the
  // root attributes `info` and /parameters from `meta` (its condition set to "wet"). Rank 0
  // writes; the others take part in the gathers.
  WetRunSummary run(const std::string& output, const h5::FileInfo& info, dem::RunMetadata meta,
                    const WetCheckpoints& checkpoints = {});

  // The seconds between fluid frames: coupling.fluid_output_interval, or automatic.
  double fluid_output_interval() const { return field_interval_; }
  double time() const { return runner_.engine().time; }  // s, the grains' (the DEM's)
  double dem_time_step() const { return runner_.time_step(); }
  double dem_critical_step() const { return runner_.critical_step(); }
  dem::Runner& runner() { return runner_; }
  const dem::Runner& runner() const { return runner_; }
  FluidCoupling& coupling() { return *coupling_; }
  const FluidCoupling& coupling() const { return *coupling_; }
  const dem::System& system() const { return system_; }
  long fluid_steps() const { return fluid_steps_; }

  // dem::CheckpointPart: the fluid's state, the coupling's memory and this loop's counters.
  void save(const h5::Group* group) const override;
  void restore(const h5::Group& group) override;

 private:
  void field_frame();

  dem::System& system_;
  WetRunSettings settings_;
  dem::Domain* domain_ = nullptr;
  dem::Runner runner_;
  std::unique_ptr<FluidCoupling> coupling_;
  double field_interval_ = 0;
  bool started_ = false;
  bool warned_substeps_ = false;
  // Output, while run() writes (rank 0 holds the writers; the others only take part).
  bool recording_fields_ = false;
  std::unique_ptr<io::H5mdWriter> writer_;
  std::unique_ptr<cfd::FluidRunWriter> fields_;
  int field_frames_ = 0;
  double last_field_time_ = -1, next_field_ = 0;
  // Counters of the loop.
  long fluid_steps_ = 0;
  std::int64_t substeps_total_ = 0;
  double seconds_coverage_ = 0, seconds_fluid_ = 0;
};

}  // namespace idem::coupling
