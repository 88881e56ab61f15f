// assemble-column: grains.h5 -> assemblies/M01.h5 ... M20.h5 (the column and its morphology series).
#include "idem/core/error.hpp"
#include "idem/io/schema.hpp"
#include "idem/io/tool.hpp"

namespace {
struct AssembleOptions {
  long seed = 1;              // grain selection seed
  int grains = 288;           // grains in the column
  double mean_diameter = 0.85e-3;  // m
  void read(idem::config::Section& root) {
    auto s = root.section("assemble", "column and M1-M20 morphology series");
    s.read("seed", seed, {"", idem::config::Range::at_least(0), "grain selection seed"});
    s.read("grains", grains, {"", idem::config::Range::at_least(1), "grains in the column"});
    s.read("mean_diameter", mean_diameter, {"m", idem::config::Range::positive(), "target mean diameter"});
  }
};
}  // namespace

int main(int argc, char** argv) {
  idem::io::ToolSpec spec;
  spec.name = "assemble-column";
  spec.summary = "build the 288-grain column and its M01-M20 morphology series (assemblies/Mxx.h5)";
  spec.usage = "assemble-column [options] grains.h5 -o ASSEMBLIES_FOLDER";
  spec.inputs_help = "a grains.h5 file (schema idem/grains) with grains.vdb beside it";
  spec.sections = {"assemble"};
  spec.min_inputs = spec.max_inputs = 1;
  spec.examples = {"assemble-column out/grains.h5 -o out/assemblies",
                   "assemble-column grains.h5 --set assemble.seed=7 -o assemblies"};
  AssembleOptions options;
  return idem::io::run_tool(
      spec, argc, argv, [&](idem::config::Section& root) { options.read(root); },
      [&](idem::io::Context& ctx) {
        // Load and check the input even though the stage is not built, so bad input is caught.
        idem::h5::File::open(ctx.inputs()[0], idem::schema::kGrains.name, idem::schema::kGrains.major);
        throw idem::NotBuiltError("the column assembly stage is not built yet (issue #5); nothing was written");
      });
}
