// segment: CT slices -> labels.h5 (threshold, distance map, marker-controlled watershed).
#include "idem/core/error.hpp"
#include "idem/io/tool.hpp"

namespace {
struct SegmentOptions {
  double voxel_size = 0;          // m; 0: take it from the input's metadata
  std::string threshold = "otsu";  // otsu | value | porosity
  void read(idem::config::Section& root) {
    auto s = root.section("segment", "CT stack to grain labels");
    s.read("voxel_size", voxel_size, {"m", idem::config::Range::non_negative(), "0: from the input"});
    s.read_choice("threshold", threshold, {"otsu", "value", "porosity"}, {"", {}, "threshold method"});
  }
};
}  // namespace

int main(int argc, char** argv) {
  idem::io::ToolSpec spec;
  spec.name = "segment";
  spec.summary = "segment a CT scan of grains into labelled grains (labels.h5)";
  spec.usage = "segment [options] SLICES_FOLDER|STACK.tif|VOLUME.h5 -o labels.h5";
  spec.inputs_help = "a folder of 2D slices, a multi-page TIFF or an HDF5 volume";
  spec.sections = {"segment"};
  spec.flags = {{"voxel-size", 0, "M", "voxel edge in metres (shorthand for --set segment.voxel_size=M)", false,
                 "segment.voxel_size"}};
  spec.min_inputs = spec.max_inputs = 1;
  spec.examples = {"segment data_samples/sand_ct/slices --voxel-size 40e-6 -o out/labels.h5",
                   "segment scan.tif --set segment.threshold=porosity -o labels.h5"};
  SegmentOptions options;
  return idem::io::run_tool(
      spec, argc, argv, [&](idem::config::Section& root) { options.read(root); },
      [&](idem::io::Context&) {
        throw idem::NotBuiltError("the segmentation stage is not built yet (issue #3); nothing was written");
      });
}
