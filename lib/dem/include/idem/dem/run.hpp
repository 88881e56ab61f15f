// Running the DEM over time: the time step (automatic or checked), frames and observables,
// self-checks, checkpoints and restarts.
//
// Self-checks stop the run with a NumericalError (exit 3) naming the grain, the step
// and the likely cause, instead of writing garbage:
//  - a position or velocity that is NaN or infinite;
//  - an overlap deeper than the partner's level-set band (beyond it φ is clamped and the
//    contact force is meaningless) or, for a grid without a band, a quarter of its diameter;
//  - mechanical energy (kinetic + elastic − work of gravity) growing beyond its budget: with
//    damping and friction it can only fall, apart from the work of external forces and moving
//    walls, so growth above `energy_growth_tolerance` of the energy in play means instability.
//
// Decomposed over MPI ranks (set_domain, domain.hpp), every rank runs the Runner: the self-checks
// and the observables are reduced over the ranks (every rank takes the same decision, so an
// error is raised on all of them at once, as is an interrupt), frames are gathered on rank 0,
// which alone holds the recording and writes the run; at the end every rank has the whole final
// state. A decomposed run's checkpoint is the serial one (rank 0 gathers the states and the shear
// histories and writes it, when any rank's clock says it is due); a restart reads it on every
// rank and cuts the blocks afresh, so a run may even restart on another number of ranks.
//
// Checkpoints hold the whole state (grains, shear histories, frames and observables recorded so
// far) in double precision, so a restart continues to the same bits as an uninterrupted run.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "idem/core/run_time.hpp"
#include "idem/core/timer.hpp"
#include "idem/dem/engine.hpp"
#include "idem/io/config.hpp"
#include "idem/io/options.hpp"
#include "idem/io/h5.hpp"
#include "idem/io/h5md.hpp"

namespace idem::dem {

// The DEM's keys of the `simulate` section.
struct DemSettings {
  double safety = 0.5;                // automatic Δt as a fraction of the critical 2/ω (timestep.hpp)
  double expected_contact_nodes = 4;  // contact nodes per side assumed by the automatic Δt
  bool force_time_step = false;       // accept a time_step beyond the stable limit
  double checkpoint_interval = 0;     // minutes of wall time between checkpoints; 0: none
  int observable_interval = 1;        // steps between observable samples
  bool analytic_spheres = false;      // exact sphere-sphere contact for exact spheres (opt-in)
  double energy_growth_tolerance = 0.1;  // fraction of the energy in play
  int check_interval = 10;            // steps between energy checks
  double rebalance_tolerance = 0.1;   // decomposed runs: re-cut the blocks beyond this imbalance
  std::string decomposition_axes = "xyz";  // decomposed runs: the axes the blocks are cut across

  // Its keys of `simulate`, their ranges and rules (options.hpp).
  static const config::OptionTable<DemSettings>& options();
  void read(config::Section& root);
  // ConfigError "simulate.KEY: ..." unless every value is usable (the Runner checks its settings).
  void check() const;
};

// The time span and frame interval (simulate.end_time, time_step, output_interval).
using TimeSettings = RunTime;

// What a run is, for analyze: written as attributes of /parameters in the run file.
struct RunMetadata {
  std::string condition = "dry";   // dry | wet
  int morphology = 0;              // 1-20 for an assembly member, 0 otherwise
  double mean_sphericity = -1;     // Krumbein, mean over grains (-1: unknown)
  double mean_sphericity_wadell = -1;
  double mean_roundness = -1;
  std::string source;              // the assembly or scene file
  // Settings that replaced the input's own (an assembly's material): "key: value (was value)",
  // written as /parameters/overrides.
  std::vector<std::string> overrides;
};

struct RunSummary {
  std::int64_t steps = 0;
  double time_step = 0;       // s
  double critical_step = 0;   // s
  double simulated = 0;       // s
  int frames = 0;
  double wall_seconds = 0;
  std::uint64_t node_checks = 0;
  double max_overlap = 0;     // m over the run
};

// Everything recorded during a run, kept until the run file is written.
struct Recording {
  std::vector<std::int64_t> frame_step;
  std::vector<double> frame_time;
  std::vector<io::ParticleFrame> frames;
  std::vector<std::string> observable_names;
  std::vector<std::string> observable_units;
  std::vector<std::int64_t> observable_step;
  std::vector<double> observable_time;
  std::vector<std::vector<double>> observable_values;  // [observable][sample]
};

// A share of a run's checkpoint kept by another object (the coupled run's fluid and loop).
// Decomposed, save() is called on every rank (it may gather), with the group on rank 0 and
// nullptr on the others; restore() on every rank.
class CheckpointPart {
 public:
  virtual ~CheckpointPart() = default;
  virtual void save(const h5::Group* group) const = 0;
  virtual void restore(const h5::Group& group) = 0;
};

class Runner {
 public:
  // `system` is the initial state; `name` names grains in messages (e.g. "M01"). ConfigError for
  // settings out of range (DemSettings::check).
  Runner(System& system, const TimeSettings& time, const DemSettings& settings);

  // The time step in use and the critical one (s).
  double time_step() const { return dt_; }
  double critical_step() const { return critical_; }

  // Restores a checkpoint written by a run with the same settings (SchemaError otherwise).
  void restore(const std::string& checkpoint, const std::string& config_text);

  // Runs to end_time, with a progress line. `checkpoint` is the checkpoint path (used when
  // checkpoint_interval > 0), `config_text` is stored in it. start(); advance() until done();
  // finish().
  RunSummary run(const std::string& checkpoint, const std::string& config_text);

  // The same run step by step, for a loop that interleaves other work between the DEM steps
  // (coupling/coupled_run.hpp): start() prepares t = 0 (forces, the first frame and
  // observables; after a restore, only the clocks); advance() takes one step with its
  // self-checks, observables and frames; finish() ends the run (decomposed: every rank then has
  // every grain) and returns its summary.
  void start();
  void advance();
  bool done() const { return engine_.step_count >= total_steps(); }
  std::int64_t total_steps() const;  // steps to end_time
  RunSummary finish();
  // The grains' external_force and external_torque are set by a coupled solver: the energy
  // check counts their work from the next step on.
  void hold_external_loads() { has_external_ = true; }
  // Whether a checkpoint is due by simulate.checkpoint_interval (decomposed: collective, rank
  // 0's clock decides), and writing one that restarts the clock.
  bool checkpoint_due() const;
  void save_checkpoint_now(const std::string& path, const std::string& config_text);

  // Writes a checkpoint of the current state (atomically) with `config_text` to check a restart.
  void save_checkpoint(const std::string& path, const std::string& config_text) const;

  // What a coupled run adds to each checkpoint (group /coupled) and reads back in restore():
  // its own state, saved and restored by the object that owns it (CheckpointPart below).
  void set_checkpoint_part(CheckpointPart* part) { part_ = part; }

  // Writes the run (H5MD) with root attributes `info`; /parameters holds `meta`, the material,
  // the time step, and per grain its shape, mass (kg) and equivalent diameter (m).
  void write(const std::string& path, const h5::FileInfo& info, const RunMetadata& meta = {}) const;
  // The same into a run file being written (a coupled run adds its fluid fields to it); the
  // caller commits it.
  void write_into(io::H5mdWriter& writer, const RunMetadata& meta = {}) const;

  const Recording& recording() const { return rec_; }
  Engine& engine() { return engine_; }
  const Engine& engine() const { return engine_; }

  // Decomposes the run over the MPI ranks of `domain` (before run(); null: serial).
  void set_domain(Domain* domain);

 private:
  void record_frame();
  void record_observables();
  void reduce_step(double external_power);
  void check_state(double start_energy_budget);
  void check_overlap() const;
  double mechanical_energy() const;
  double synchronized_energy() const;

  System& sys_;
  Domain* domain_ = nullptr;
  // The statistics and sums of the step just taken over all grains (over every rank when
  // decomposed): contacts, wall power, kinetic energies, non-finite grains.
  ContactStats stats_;
  double power_ = 0;
  double kinetic_[4] = {0, 0, 0, 0};
  int nonfinite_ = -1;  // a grain with a non-finite state, or -1
  TimeSettings time_;
  DemSettings settings_;
  Engine engine_;
  double dt_ = 0, critical_ = 0;
  std::int64_t next_frame_ = 0;
  Recording rec_;
  double work_external_ = 0;   // J, by external forces (fluid) and moving walls
  double work_at_step_start_ = 0;  // J, the same up to the start of the step just taken
  double energy0_ = 0;         // J, mechanical energy at t = 0 (relative to the start positions)
  double budget_ = 0;          // J, the largest energy in play so far (scale of the energy check)
  std::vector<Eigen::Vector3d> start_position_;
  double max_overlap_ = 0;
  CheckpointPart* part_ = nullptr;
  std::uint64_t node_checks_ = 0;  // over this process's steps (a restart counts from there)
  Timer wall_, since_checkpoint_;  // from start()
  bool has_external_ = false;  // external forces are set (a coupled run)
  struct Saved {
    Eigen::Vector3d position, velocity, body_momentum;
  };
  std::vector<Saved> saved_;   // state at the start of a checked step
};

}  // namespace idem::dem
