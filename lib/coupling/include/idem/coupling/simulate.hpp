// The simulate tool's work: what a YAML scene or an assembly asks for, run by the right engine.
//
//   scene with grains, no fluid    dry iDEM (lib/dem)
//   scene with a fluid, no grains  the fluid alone (lib/cfd)
//   scene with grains and a fluid  CFD-iDEM (wet_run.hpp)
//   assembly (idem/assembly)       the collapse column, dry, or wet (CFD-iDEM) when the configuration
//                                  has scene.fluid (its box may be left to the column's tank,
//                                  wet_run.hpp); the gate is released at t = 0
//
// The output is an H5MD run; with `simulate.checkpoint_interval` > 0 a checkpoint is written
// beside it (RUN.checkpoint.h5) every so many minutes, and `--restart CHECKPOINT` continues a run
// from one to the same bits (with the same input and configuration: the checkpoint records the
// resolved configuration and a restart with other settings is refused). The checkpoint is
// removed when the run completes. Dry and wet runs alike (wet_run.hpp: the fluid's share).
#pragma once

#include <string>

#include "idem/cfd/options.hpp"
#include "idem/coupling/coupled_step.hpp"
#include "idem/dem/run.hpp"
#include "idem/dem/scene.hpp"
#include "idem/io/config.hpp"

namespace idem::io {
class Context;
}

namespace idem::coupling {

struct SimulateOptions {
  cfd::SimulateOptions time;   // simulate.end_time, time_step, output_interval
  dem::DemSettings dem;        // the DEM's keys of `simulate`
  dem::DemScene scene;         // scene: gravity, material, shapes, grains, walls
  cfd::FluidOptions fluid;     // scene.fluid
  CouplingOptions coupling;    // coupling (read always, used by wet runs with grains)
  bool wet = false;

  void read(config::Section& root);
};

void run_simulate(const SimulateOptions& options, io::Context& context);

}  // namespace idem::coupling
