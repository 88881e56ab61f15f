// edt-build: labels.h5 -> grains.h5 + grains.vdb (signed smoothed level sets, nodes, mass properties).
// The work is levelset::run_edt_build (lib/levelset/include/idem/levelset/edt_build.hpp).
#include "idem/io/tool.hpp"
#include "idem/levelset/edt_build.hpp"

int main(int argc, char** argv) {
  idem::io::ToolSpec spec;
  spec.name = "edt-build";
  spec.summary = "turn labelled grains into signed, smoothed level sets with surface nodes (grains.h5 + grains.vdb)";
  spec.usage = "edt-build [options] labels.h5 -o grains.h5";
  spec.description =
      "For every grain: exact signed Euclidean distance transform of its voxels (negative inside, in m,\n"
      "anisotropic voxels allowed), Gaussian smoothing, mass properties from the smoothed Heaviside,\n"
      "resampling into the principal (body) frame, surface nodes on phi = 0 about d/10 apart, Krumbein\n"
      "and Wadell sphericity and Wadell roundness. grains.h5 (idem/grains) holds one row per grain and\n"
      "the nodes; grains.vdb beside it (same stem) holds one OpenVDB narrow-band grid per grain,\n"
      "grain_<id>, in the body frame. Grains with fewer than edt_build.min_voxels voxels are skipped\n"
      "with a warning naming them. Same input and settings give the same files on any thread count.";
  spec.inputs_help = "a labels.h5 file (schema idem/labels)";
  spec.sections = {"edt_build"};
  spec.min_inputs = spec.max_inputs = 1;
  spec.examples = {"edt-build out/labels.h5 -o out/grains.h5     # also writes out/grains.vdb",
                   "edt-build labels.h5 --set edt_build.smoothing=1.5 -o grains.h5",
                   "edt-build data_samples/sand_ct/truth.h5 --set edt_build.node_spacing=0.08 -o /tmp/grains.h5"};
  idem::levelset::EdtBuildOptions options;
  return idem::io::run_tool(
      spec, argc, argv, [&](idem::config::Section& root) { options.read(root); },
      [&](idem::io::Context& ctx) { idem::levelset::run_edt_build(options, ctx); });
}
