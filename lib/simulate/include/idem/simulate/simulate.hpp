// The simulate tool's work: what a YAML scene or an assembly asks for, run by the right engine.
// This layer stands above dem, cfd and coupling; it owns the `simulate` section, the run file's
// schema and the dispatch.
//
//   kind    input                                  engine
//   dry     a scene with grains and no fluid,      iDEM (dem::Runner)
//           or an assembly without scene.fluid
//   fluid   a scene with a fluid and no grains     the fluid alone (cfd::run_fluid)
//   wet     a scene with grains and a fluid,       CFD-iDEM (coupling::CoupledRun); an assembly's
//           or an assembly with scene.fluid        scene.fluid may leave its box to the column's
//                                                  tank (coupling::tank_box)
//
// Only the settings a run of that kind uses are read, and a setting it would ignore is refused
// (ConfigError naming the key, where it was given and why it cannot act), so that what is
// accepted acts:
//   - the `coupling` section, except in a wet run;
//   - the DEM's keys of `simulate` (safety, checkpoint_interval, …), scene.gravity excepted, and
//     scene.material, shapes, grains, walls and level_sets in a fluid run, and --restart (the
//     fluid alone keeps no checkpoints);
//   - scene.shapes, grains, walls and level_sets in an assembly run (the assembly brings its own).
// In an assembly run the scene.material keys the user gives override the assembly's material:
// each is logged and written to /parameters/overrides as "key: value (assembly: value)", and
// /parameters holds the material that acted. density, friction, normal_stiffness,
// shear_stiffness (or poisson_ratio, from which k_s = k_n / (2(1 + ν)) follows, as for a scene)
// global_damping, rotational_damping and the contact law (traction, with its stiffnesses per
// area: by default the assembly's k_n over the area of a node at d/10, dem/scene.hpp
// complete_traction, on the assembly's own node areas) can be overridden. scene.wall_friction and scene.wall_release_time (dem/scene.hpp)
// set the assembly's walls by name (floor, back, side_y0, side_y1, gate), logged and listed the
// same way: a column can settle behind its gate before it opens (wall_release_time.gate), and
// its side walls can be smoother than the grains (wall_friction.side_*).
//
// Output. Every run writes one H5MD run file (schema idem/run, docs/file-formats.md). Before the
// loop starts the run's output size is estimated and logged; beyond simulate.max_output_size
// (GB) the run is refused with the figures and what to change (fewer frames, or a larger limit).
// With simulate.checkpoint_interval > 0 (dry and wet runs) a checkpoint is written beside it
// (RUN.checkpoint.h5) every so many minutes, and `--restart CHECKPOINT` continues a run from one
// to the same bits (with the same input and configuration: the checkpoint records the resolved
// configuration and a restart with other settings is refused). The checkpoint is removed when
// the run completes.
#pragma once

#include <string>
#include <vector>

#include "idem/cfd/options.hpp"
#include "idem/core/run_time.hpp"
#include "idem/coupling/coupled_step.hpp"
#include "idem/dem/run.hpp"
#include "idem/dem/scene.hpp"
#include "idem/io/config.hpp"

namespace idem::io {
class Context;
}

namespace idem::simulate {

enum class RunKind {
  kAny,    // no input known (--print-config alone): every section is read, for the listing
  kDry,
  kFluid,
  kWet,
};
const char* run_kind_name(RunKind kind);

struct SimulateOptions {
  RunTime time;                        // simulate.end_time, time_step, output_interval
  double max_output_size = 20;         // GB: a run whose file would be larger is refused
  dem::DemSettings dem;                // the DEM's keys of `simulate`
  dem::DemScene scene;                 // scene: gravity, material, shapes, grains, walls
  cfd::FluidOptions fluid;             // scene.fluid
  coupling::CouplingOptions coupling;  // coupling (wet runs)
  RunKind kind = RunKind::kAny;
  bool assembly = false;               // the input is an assembly
  std::vector<std::string> material_overrides;  // scene.material keys given for an assembly run

  // Reads the sections a run of this kind uses, decided by `inputs` (an assembly, or a YAML
  // scene whose keys are already in the configuration; none: kAny) and by the configuration
  // (scene.grains, scene.fluid). ConfigError for a setting the run would ignore (above).
  void read(config::Section& root, const std::vector<std::string>& inputs);
};

// Runs what the options ask for on ctx.inputs()[0], writing ctx.output().
void run_simulate(const SimulateOptions& options, io::Context& context);

}  // namespace idem::simulate
