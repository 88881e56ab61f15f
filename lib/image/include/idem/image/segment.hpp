// The segment stage: a CT scan of grains -> labels.h5 (idem/labels, docs/file-formats.md).
//
//   read (stack_io) -> denoise (optional; median or non-local means, slice-wise)
//   -> threshold (Otsu by default, a value, or a target porosity) -> fill enclosed pores
//   -> exact distance map -> h-maxima markers -> marker-controlled watershed (watershed.hpp)
//   -> merge over-segmented fragments by contact ratio (regions.hpp)
//   -> drop small grains (and, if asked, grains cut by the border) -> relabel 1..N
//
// Every step is deterministic and independent of the thread count. Before anything large is
// allocated, the peak memory of the run is estimated from the input's shape and compared with
// the memory available; a volume that would not fit is refused with both figures.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "idem/image/stack_io.hpp"
#include "idem/io/config.hpp"
#include "idem/io/options.hpp"
#include "idem/io/labels_file.hpp"

namespace idem::io {
class Context;
}

namespace idem::image {

// Defaults and why. Markers are seeded generously and fragments merged afterwards: a small h
// (0.2 voxel: neighbouring distance values, square roots of integers, differ by as little as a
// few hundredths of a voxel, so shallower maxima are discretisation noise) keeps the maxima of
// small grains pressed against large ones, whose depth can be well under a voxel, and the
// contact ratio then tells a spurious split from a real contact far better than any h does: on
// data_samples/sand_ct true contacts have ratios up to 0.7 (median 0.19), while pieces of one
// grain split by a spurious marker mostly share interfaces of ratio 1 to 3 (median 1.7), so the
// merge threshold is 1 (merge when the interface is as large as the smaller label's equivalent
// cross-section; 0.9 to 1.2 give the same scores within 1 %, on that sample and on three others
// made with other seeds). With h = 2 voxels and no merge, 25 % of that sample's grains are lost
// to under-segmentation.
struct SegmentOptions {
  double voxel_size = 0;             // m; 0: from the input (an HDF5 voxel_size attribute)
  std::string dataset;               // HDF5 input: the 3D dataset; "": /image or the only 3D one
  bool invert = false;               // grains are darker than the pore
  std::string denoise = "none";      // none | median | nlmeans
  int median_size = 3;               // voxels, 3 or 5 (slice-wise median)
  double nlmeans_h = 0;              // intensity units of the input; 0: the estimated noise sd
  std::string threshold = "otsu";    // otsu | value | porosity
  double threshold_value = 0;        // intensity units of the input; solid is brighter
  double target_porosity = 0.4;      // pore fraction for threshold: porosity
  bool fill_holes = true;            // enclosed pores become solid
  int connectivity = 26;             // 6 or 26, of the solid (markers, watershed)
  double marker_h = 0.2;             // h of the h-maxima, in marker_h_unit
  std::string marker_h_unit = "voxels";  // voxels | m
  double merge_ratio = 1.0;          // contact ratio at or above which two labels merge; 0: off
  long min_grain_voxels = 64;        // smaller grains are dropped
  bool drop_border_grains = false;   // drop grains with a voxel on a face of the volume
  double memory_limit = 0;           // bytes the run may use; 0: the memory available

  // The keys of `segment`, their ranges and names (options.hpp).
  static const config::OptionTable<SegmentOptions>& options();
  void read(config::Section& root);
  // ConfigError "segment.KEY: ..." unless every value is usable (segment_image checks).
  void check() const;
};

struct SegmentReport {
  std::array<std::size_t, 3> shape{};  // nz, ny, nx
  double voxel_size = 0;               // m
  int threshold = 0;                   // on the stored 16-bit values (solid: > threshold)
  double threshold_input = 0;          // the same in the input's intensity units
  double threshold_porosity = 0;       // pore fraction right after thresholding
  double noise_sigma = 0;              // estimated (when nlmeans ran), input units
  std::uint64_t holes_filled = 0;      // voxels
  std::uint32_t markers = 0;
  std::uint32_t merges = 0;
  std::uint32_t dropped_small = 0, dropped_border = 0;
  std::uint32_t grains = 0;
  double porosity = 0;                 // pore fraction of the final labels
  double seconds = 0;                  // wall time of segment_image
};

struct SegmentResult {
  io::LabelVolume labels;  // 1..grains, consecutive; voxel_size set; ids and voxel_counts filled
  SegmentReport report;
};

// Segments an image already in memory (consumed). voxel_size in m (> 0). ConfigError for
// options out of range (SegmentOptions::check).
SegmentResult segment_image(CtImage ct, double voxel_size, const SegmentOptions& options);

// Probes `path`, resolves the voxel size (options, else the file's), checks the memory estimate
// against what is available, reads and segments. ConfigError without a voxel size; IoError when
// the volume would not fit.
SegmentResult segment_path(const std::string& path, const SegmentOptions& options);

// Peak bytes of a segment run on a volume of shape {nz, ny, nx}: about 12 bytes per voxel (the
// distance map, the reconstruction and the labels, each 4 bytes, held together while markers
// are found; the watershed's queue fits in the space the reconstruction freed), plus what
// reading needs on top of the 16-bit volume, plus a fixed 64 MiB for libraries and buffers.
std::uint64_t segment_peak_bytes(const std::array<std::size_t, 3>& shape, double read_overhead_per_voxel = 0);

// Memory this process can still take: MemAvailable from /proc/meminfo (sysconf's available
// pages where there is no /proc), capped by a cgroup v2 limit when one is set.
std::uint64_t available_memory_bytes();

// Throws IoError("... needs about X, Y available ...") when `needed` exceeds the limit
// (memory_limit when > 0, else available_memory_bytes()).
void check_memory(std::uint64_t needed, double memory_limit, const std::string& what);

// The segment tool: reads ctx.inputs()[0], writes labels.h5 at ctx.output() and prints the summary.
void run_segment(const SegmentOptions& options, io::Context& ctx);

}  // namespace idem::image
