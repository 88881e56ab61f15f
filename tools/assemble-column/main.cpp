// assemble-column: grains.h5 -> assemblies/M01.h5 ... M20.h5 (the column and its morphology series).
#include "idem/assembly/column.hpp"
#include "idem/io/tool.hpp"

int main(int argc, char** argv) {
  idem::io::ToolSpec spec;
  spec.name = "assemble-column";
  spec.summary = "build the 288-grain collapse column and its M01-M20 morphology series (assemblies/Mxx.h5)";
  spec.usage = "assemble-column [options] grains.h5 -o ASSEMBLIES_FOLDER";
  spec.description =
      "Picks 6 x 48 grains (seeded) among the complete grains above assemble.min_voxels whose equivalent\n"
      "diameter is within [band_min, band_max] x their median, scales them to a mean diameter of 0.85 mm,\n"
      "lays them on a lattice between a floor, a back wall, two side walls and a gate released at t = 0,\n"
      "and morphs every grain from its imaged shape (M01) to the sphere of the same mass (M20); a grain\n"
      "whose morph fails is replaced by the next one (assemble.strict: an error). Writes Mxx.h5 + Mxx.vdb\n"
      "per member, series.csv (mean sphericity, roundness, friction and mass error per member, and the\n"
      "selection) and skipped.csv (the grains dropped, with the reason).";
  spec.inputs_help = "a grains.h5 file (schema idem/grains) with grains.vdb beside it";
  spec.sections = {"assemble"};
  spec.min_inputs = spec.max_inputs = 1;
  spec.examples = {"assemble-column out/grains.h5 -o out/assemblies",
                   "assemble-column grains.h5 --set assemble.morphologies=[1,10,20] -o assemblies",
                   "assemble-column grains.h5 --set assemble.seed=7 --set assemble.mean_diameter=0.8e-3 -o assemblies",
                   "assemble-column grains.h5 --set assemble.band_min=0.8 --set assemble.band_max=1.25 -o assemblies"};
  idem::assembly::AssembleOptions options;
  return idem::io::run_tool(
      spec, argc, argv, [&](idem::config::Section& root) { options.read(root); },
      [&](idem::io::Context& ctx) { idem::assembly::run_assemble(options, ctx); });
}
