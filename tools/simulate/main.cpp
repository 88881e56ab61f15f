// simulate: an assembly or a YAML scene -> an H5MD run (dry iDEM, or CFD-iDEM when wet).
#include <optional>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"
#include "idem/io/schema.hpp"
#include "idem/io/tool.hpp"

namespace {
struct SimulateOptions {
  double end_time = 0.45;                // s
  std::optional<double> time_step;       // s; nullopt: automatic
  double output_interval = 1.0e-3;       // s
  void read(idem::config::Section& root) {
    using idem::config::Range;
    auto s = root.section("simulate", "time integration and output");
    s.read("end_time", end_time, {"s", Range::positive(), "simulated time"});
    s.read_auto("time_step", time_step, {"s", Range::positive(), "DEM time step"});
    s.read("output_interval", output_interval, {"s", Range::positive(), "time between frames"});
    root.skip("scene");  // read by the DEM stage once it is built
  }
};
}  // namespace

int main(int argc, char** argv) {
  idem::io::ToolSpec spec;
  spec.name = "simulate";
  spec.summary = "run image-based DEM (dry) or resolved CFD-iDEM (wet) on an assembly or a YAML scene";
  spec.usage = "simulate [options] ASSEMBLY.h5|SCENE.yaml -o RUN.h5";
  spec.inputs_help = "an assembly (schema idem/assembly) or a YAML scene (keys 'scene' and 'simulate')";
  spec.sections = {"scene", "simulate"};
  spec.min_inputs = spec.max_inputs = 1;
  spec.yaml_inputs_are_config = true;
  spec.examples = {"simulate out/assemblies/M01.h5 -o out/runs/M01_dry.h5",
                   "simulate configs/scenes/sphere_on_wall.yaml -o sphere.h5 --set simulate.end_time=0.1"};
  SimulateOptions options;
  return idem::io::run_tool(
      spec, argc, argv, [&](idem::config::Section& root) { options.read(root); },
      [&](idem::io::Context& ctx) {
        // Load and check the input even though the stage is not built, so bad input is caught.
        const std::string& in = ctx.inputs()[0];
        if (!idem::ends_with(in, ".yaml") && !idem::ends_with(in, ".yml"))
          idem::h5::File::open(in, idem::schema::kAssembly.name, idem::schema::kAssembly.major);
        throw idem::NotBuiltError("the iDEM simulation stage is not built yet (issue #4); nothing was written");
      });
}
