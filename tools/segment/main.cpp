// segment: CT slices -> labels.h5 (threshold, distance map, marker-controlled watershed).
// The work is image::run_segment (lib/image/include/idem/image/segment.hpp).
#include "idem/image/segment.hpp"
#include "idem/io/tool.hpp"

int main(int argc, char** argv) {
  idem::io::ToolSpec spec;
  spec.name = "segment";
  spec.summary = "segment a CT scan of grains into labelled grains (labels.h5)";
  spec.usage = "segment [options] SLICES_FOLDER|STACK.tif|VOLUME.h5 -o labels.h5";
  spec.description =
      "Thresholds the scan (Otsu by default, or a value, or a target porosity; optional slice-wise\n"
      "median or non-local-means denoising first), fills enclosed pores, computes the exact distance\n"
      "map of the solid, seeds one marker per h-maximum of it and floods the solid from the markers\n"
      "(watershed; identical results on any thread count). Labels that share an interface as wide as\n"
      "the smaller one's cross-section are merged (over-segmentation), small grains are dropped, and\n"
      "the grains are numbered 1..N. Writes labels.h5 (idem/labels) and prints a one-line summary.\n"
      "Slices in a folder are read in natural name order (slice_9 before slice_10). The voxel size\n"
      "(metres) is required unless an HDF5 input carries a voxel_size attribute. Before reading,\n"
      "the memory the run needs is estimated and compared with the memory available.";
  spec.inputs_help = "a folder of 2D slices, a multi-page TIFF or an HDF5 volume";
  spec.sections = {"segment"};
  spec.flags = {{"voxel-size", 0, "M", "voxel edge in metres (shorthand for --set segment.voxel_size=M)", false,
                 "segment.voxel_size"},
                {"dataset", 0, "NAME", "HDF5 input: the 3D dataset to read (shorthand for --set segment.dataset=NAME)",
                 false, "segment.dataset"}};
  spec.min_inputs = spec.max_inputs = 1;
  spec.examples = {"segment data_samples/sand_ct/slices --voxel-size 40e-6 -o out/labels.h5",
                   "segment scan.tif --voxel-size 12e-6 --set segment.denoise=median -o labels.h5",
                   "segment scan.tif --voxel-size 12e-6 --set segment.threshold=porosity "
                   "--set segment.target_porosity=0.38 -o labels.h5",
                   "segment volume.h5 --dataset /recon --set segment.denoise=nlmeans -o labels.h5"};
  idem::image::SegmentOptions options;
  return idem::io::run_tool(
      spec, argc, argv, [&](idem::config::Section& root) { options.read(root); },
      [&](idem::io::Context& ctx) { idem::image::run_segment(options, ctx); });
}
