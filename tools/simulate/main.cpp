// simulate: an assembly or a YAML scene -> an H5MD run (dry iDEM, the fluid alone, or CFD-iDEM).
#include "idem/simulate/simulate.hpp"
#include "idem/io/tool.hpp"

int main(int argc, char** argv) {
  idem::io::ToolSpec spec;
  spec.name = "simulate";
  spec.summary = "run image-based DEM (dry) or resolved CFD-iDEM (wet) on an assembly or a YAML scene";
  spec.usage = "simulate [options] ASSEMBLY.h5|SCENE.yaml -o RUN.h5";
  spec.description =
      "Grains move by Newton-Euler with node-to-surface level-set contact (paper eqs. 3-15): every\n"
      "surface node of one grain is tested in its partner's level set, and the partner's nodes in its\n"
      "own. The time step is automatic (from the stiffest contact) unless simulate.time_step is set;\n"
      "a step beyond the stable limit is refused unless simulate.force_time_step is true. The run stops\n"
      "with exit 3 on NaN, an overlap beyond the level set's band, or energy growing without a source.\n"
      "A scene with a `fluid` section and no grains runs the fluid alone (incompressible Navier-Stokes\n"
      "on a staggered grid, RK3 with an FFT pressure projection) and writes its fields and RUN.xdmf.\n"
      "Grains in a fluid run CFD-iDEM: the fluid advances every coupling.dem_substeps DEM steps.\n"
      "A run reads only the settings its kind uses and refuses the others with the reason (e.g. a\n"
      "coupling section on a dry run); on an assembly, scene.material keys override its material\n"
      "(recorded in /parameters/overrides). The run's file size is estimated before it starts and\n"
      "refused beyond simulate.max_output_size.";
  spec.inputs_help = "an assembly (schema idem/assembly) or a YAML scene (keys 'scene' and 'simulate')";
  spec.sections = {"scene", "simulate", "coupling"};
  spec.flags = {{"restart", 0, "CHECKPOINT", "continue from a checkpoint (simulate.checkpoint_interval writes them)"}};
  spec.min_inputs = spec.max_inputs = 1;
  spec.yaml_inputs_are_config = true;
  spec.examples = {"simulate out/assemblies/M01.h5 -o out/runs/M01_dry.h5",
                   "simulate configs/scenes/sphere_on_wall.yaml -o sphere.h5",
                   "simulate M01.h5 --set simulate.checkpoint_interval=10 -o M01.h5   # then: --restart M01.checkpoint.h5",
                   "simulate configs/scenes/cavity_re100.yaml -o cavity.h5 --set simulate.end_time=1"};
  idem::simulate::SimulateOptions options;
  return idem::io::run_tool(
      spec, argc, argv,
      idem::io::ReadOptionsForInputs(
          [&](idem::config::Section& root, const std::vector<std::string>& inputs) { options.read(root, inputs); }),
      [&](idem::io::Context& ctx) { idem::simulate::run_simulate(options, ctx); });
}
