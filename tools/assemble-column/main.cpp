// assemble-column: grains.h5 -> assemblies/M01.h5 ... M20.h5 (the column and its morphology series).
#include "idem/assembly/column.hpp"
#include "idem/io/tool.hpp"

int main(int argc, char** argv) {
  idem::io::ToolSpec spec;
  spec.name = "assemble-column";
  spec.summary = "build the 288-grain collapse column and its M01-M20 morphology series (assemblies/Mxx.h5)";
  spec.usage = "assemble-column [options] grains.h5 -o ASSEMBLIES_FOLDER";
  spec.description =
      "Picks 6 x 48 grains (seeded), scales them to a mean diameter of 0.85 mm, lays them on a lattice\n"
      "between a floor, a back wall, two side walls and a gate released at t = 0, and morphs every grain\n"
      "from its imaged shape (M01) to the sphere of the same mass (M20). Writes Mxx.h5 + Mxx.vdb per\n"
      "member and series.csv (mean sphericity, roundness, friction and mass error per member).";
  spec.inputs_help = "a grains.h5 file (schema idem/grains) with grains.vdb beside it";
  spec.sections = {"assemble"};
  spec.min_inputs = spec.max_inputs = 1;
  spec.examples = {"assemble-column out/grains.h5 -o out/assemblies",
                   "assemble-column grains.h5 --set assemble.morphologies=[1,10,20] -o assemblies",
                   "assemble-column grains.h5 --set assemble.seed=7 --set assemble.mean_diameter=0.8e-3 -o assemblies"};
  idem::assembly::AssembleOptions options;
  return idem::io::run_tool(
      spec, argc, argv, [&](idem::config::Section& root) { options.read(root); },
      [&](idem::io::Context& ctx) { idem::assembly::run_assemble(options, ctx); });
}
