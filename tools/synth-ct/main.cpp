// synth-ct: makes a synthetic CT scan of a sand pack and its ground truth (data_samples/).
#include "idem/image/synthetic_ct.hpp"
#include "idem/io/tool.hpp"

int main(int argc, char** argv) {
  idem::io::ToolSpec spec;
  spec.name = "synth-ct";
  spec.summary = "make a synthetic CT scan of irregular sand grains, with its ground-truth labels";
  spec.usage = "synth-ct [options] -o FOLDER";
  spec.description =
      "Grains are Gaussian random spheres on random triaxial ellipsoids, packed densely and\n"
      "touching; the scan has partial-volume blur, noise, a slow intensity drift and cupping.\n"
      "For real-like scans (off by default): a wide truncated size distribution, hollow and\n"
      "broken shells, pores inside grains and dust (configs/synth_real.yaml).\n"
      "Writes FOLDER/slices/slice_NNNN.tif (16-bit), FOLDER/truth.h5 (idem/labels, with nominal\n"
      "centres, diameters, orientations and kinds: 0 grain, 1 shell, 2 dust) and\n"
      "FOLDER/synth_ct.yaml (the settings used).\n"
      "The same seed and settings give byte-identical files on any thread count.";
  spec.sections = {"synth_ct"};
  spec.flags = {{"seed", 0, "N", "random seed (shorthand for --set synth_ct.seed=N)", false, "synth_ct.seed"}};
  spec.max_inputs = 0;
  spec.examples = {
      "synth-ct -o data_samples/sand_ct                      # the shipped sample (seed 1)",
      "synth-ct -c data_samples/sand_ct/synth_ct.yaml -o /tmp/again   # reproduce it exactly",
      "synth-ct --set synth_ct.size=[256,256,256] --set synth_ct.grain_count=1600 -o big_ct",
      "synth-ct -c configs/synth_real.yaml -o real_ct               # 300^3, 800 labels, shells, dust",
  };
  idem::image::SyntheticCtOptions options;
  return idem::io::run_tool(
      spec, argc, argv, [&](idem::config::Section& root) { options.read(root); },
      [&](idem::io::Context& ctx) { idem::image::run_synth_ct(options, ctx); });
}
