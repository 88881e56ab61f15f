// edt-build: labels.h5 -> grains.h5 + grains.vdb (signed smoothed level sets, nodes, mass properties).
#include "idem/core/error.hpp"
#include "idem/io/schema.hpp"
#include "idem/io/tool.hpp"

namespace {
struct EdtBuildOptions {
  double smoothing = 1.0;      // voxels, Gaussian sigma
  double node_spacing = 0.1;   // fraction of the equivalent diameter
  void read(idem::config::Section& root) {
    auto s = root.section("edt_build", "grain labels to level sets");
    s.read("smoothing", smoothing, {"voxels", idem::config::Range::non_negative(), "Gaussian sigma"});
    s.read("node_spacing", node_spacing, {"d", idem::config::Range::open_closed(0, 1), "surface node spacing"});
  }
};
}  // namespace

int main(int argc, char** argv) {
  idem::io::ToolSpec spec;
  spec.name = "edt-build";
  spec.summary = "turn labelled grains into signed, smoothed level sets with surface nodes (grains.h5 + grains.vdb)";
  spec.usage = "edt-build [options] labels.h5 -o grains.h5";
  spec.inputs_help = "a labels.h5 file (schema idem/labels)";
  spec.sections = {"edt_build"};
  spec.min_inputs = spec.max_inputs = 1;
  spec.examples = {"edt-build out/labels.h5 -o out/grains.h5     # also writes out/grains.vdb",
                   "edt-build labels.h5 --set edt_build.smoothing=1.5 -o grains.h5"};
  EdtBuildOptions options;
  return idem::io::run_tool(
      spec, argc, argv, [&](idem::config::Section& root) { options.read(root); },
      [&](idem::io::Context& ctx) {
        // Load and check the input even though the stage is not built, so bad input is caught.
        idem::h5::File::open(ctx.inputs()[0], idem::schema::kLabels.name, idem::schema::kLabels.major);
        throw idem::NotBuiltError("the level-set stage is not built yet (issue #3); nothing was written");
      });
}
