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
      "For every grain: exact signed Euclidean distance transform of its voxels (negative inside,\n"
      "anisotropic voxels allowed), Gaussian smoothing, re-distancing, mass properties from the smoothed\n"
      "Heaviside, resampling into the principal (body) frame, surface nodes on phi = 0 about d/10 apart,\n"
      "Krumbein and Wadell sphericity and Wadell roundness, all in voxel units (any voxel size from\n"
      "0.1 um to 1 mm). Grains larger than edt_build.max_voxels_per_diameter voxels across are resampled\n"
      "to it first. grains.h5 (idem/grains) holds one row per grain and the nodes; grains.vdb beside it\n"
      "(same stem) holds one OpenVDB narrow-band grid per grain, grain_<id>, in the body frame, in voxels.\n"
      "Size rules (min_voxels, min_diameter, min_diameter_relative, border: flag|drop) skip dust and\n"
      "fragments; a grain whose build fails is skipped too (edt_build.strict: fail instead). Skipped\n"
      "labels and their reasons are in grains.h5 /skipped; STEM_sizes.csv and STEM_sizes.png give the\n"
      "size distribution. Same input and settings give the same files on any thread count.";
  spec.inputs_help = "a labels.h5 file (schema idem/labels)";
  spec.sections = {"edt_build"};
  spec.min_inputs = spec.max_inputs = 1;
  spec.examples = {"edt-build out/labels.h5 -o out/grains.h5     # also writes out/grains.vdb",
                   "edt-build labels.h5 --set edt_build.smoothing=1.5 -o grains.h5",
                   "edt-build scan_labels.h5 --set edt_build.min_diameter_relative=0.3 --set edt_build.border=drop -o grains.h5",
                   "edt-build data_samples/sand_ct/truth.h5 --set edt_build.node_spacing=0.08 -o /tmp/grains.h5"};
  idem::levelset::EdtBuildOptions options;
  return idem::io::run_tool(
      spec, argc, argv, [&](idem::config::Section& root) { options.read(root); },
      [&](idem::io::Context& ctx) { idem::levelset::run_edt_build(options, ctx); });
}
