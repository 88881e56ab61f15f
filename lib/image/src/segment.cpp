// The segment stage: CT scan -> labels.h5. See segment.hpp for the pipeline, watershed.hpp and
// regions.hpp for the methods and their references.
#include "idem/image/segment.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/strings.hpp"
#include "idem/core/timer.hpp"
#include "idem/image/denoise.hpp"
#include "idem/image/edt.hpp"
#include "idem/image/regions.hpp"
#include "idem/image/threshold.hpp"
#include "idem/image/watershed.hpp"
#include "idem/io/schema.hpp"
#include "idem/io/tool.hpp"

namespace idem::image {

using config::Range;
using config::Spec;

const config::OptionTable<SegmentOptions>& SegmentOptions::options() {
  using O = SegmentOptions;
  static const config::OptionTable<O> table{{
      {"voxel_size", &O::voxel_size,
       {"m", Range::non_negative(), "edge of a cubic voxel; 0: from the input's voxel_size attribute (HDF5)"}},
      {"dataset", &O::dataset, {"", {}, "HDF5 input: the 3D dataset; empty: /image, or the only 3D dataset"}},
      {"invert", &O::invert, {"", {}, "grains are darker than the pore"}},
      config::choice("denoise", &O::denoise,
                     config::names({{"none", ""}, {"median", "cv::medianBlur"}, {"nlmeans", "cv::fastNlMeansDenoising"}}),
                     {"", {}, "slice-wise denoising before thresholding"}),
      {"median_size", &O::median_size, {"voxels", Range::values({3, 5}), "median window edge"}},
      {"nlmeans_h", &O::nlmeans_h,
       {"intensity", Range::non_negative(), "non-local means strength; 0: the estimated noise sd"}},
      config::choice("threshold", &O::threshold,
                     config::names({{"otsu", "Otsu's method"},
                                    {"value", "threshold_value"},
                                    {"porosity", "the value that gives target_porosity"}}),
                     {"", {}, "how solid is told from pore"}),
      {"threshold_value", &O::threshold_value,
       {"intensity", Range::any(), "with threshold: value (required); voxels brighter are solid (darker with invert)"}},
      {"target_porosity", &O::target_porosity,
       {"", Range::closed(0, 1), "with threshold: porosity (required); the pore fraction to reach"}},
      {"fill_holes", &O::fill_holes, {"", {}, "fill pores not connected to the volume's faces"}},
      {"connectivity", &O::connectivity, {"", Range::values({6, 26}), "solid connectivity"}},
      {"marker_h", &O::marker_h,
       {"voxels or m", Range::non_negative(),
        "h-maxima depth: a distance-map maximum seeds a grain only if it stands this far above the saddle "
        "to a higher one"}},
      config::choice("marker_h_unit", &O::marker_h_unit, config::names({{"voxels", ""}, {"m", ""}}),
                     {"", {}, "unit of marker_h"}),
      {"merge_ratio", &O::merge_ratio,
       {"", Range::non_negative(),
        "merge two labels whose interface area is at least this times the equivalent-sphere cross-section "
        "of the smaller; 0: no merging"}},
      {"min_grain_voxels", &O::min_grain_voxels, {"voxels", Range::at_least(0), "smaller grains are dropped"}},
      {"drop_border_grains", &O::drop_border_grains, {"", {}, "drop grains with a voxel on a face of the volume"}},
      {"memory_limit", &O::memory_limit,
       {"bytes", Range::non_negative(), "memory the run may use; 0: what the system has available"}},
  }};
  return table;
}

void SegmentOptions::read(config::Section& root) {
  config::Section s = root.section("segment", "CT scan to grain labels (threshold, distance map, watershed)");
  options().read(s, *this);
  // What the user must give with a threshold rule (a struct filled in code has its defaults).
  if (threshold == "value" && !s.has("threshold_value"))
    s.fail("threshold", "is 'value' but segment.threshold_value is not given");
  if (threshold == "porosity" && !s.has("target_porosity"))
    s.fail("threshold", "is 'porosity' but segment.target_porosity is not given");
}

void SegmentOptions::check() const { options().check(*this, "segment"); }

namespace {

std::string shape_text(const std::array<std::size_t, 3>& s) { return cat(s[2], " x ", s[1], " x ", s[0]); }

// The stored 16-bit threshold t (solid: stored > t) for an input-units value: input > value
// means offset + scale * stored > value.
int stored_threshold(double value, const CtImage& ct) {
  // With invert (scale < 0) the same inequality reads input < value: darker is solid.
  const double t = std::floor((value - ct.offset) / ct.scale);
  return static_cast<int>(std::clamp(t, -1.0, 65535.0));
}

double input_value(int stored, const CtImage& ct) { return ct.offset + ct.scale * (stored + 0.5); }

}  // namespace

std::uint64_t segment_peak_bytes(const std::array<std::size_t, 3>& shape, double read_overhead_per_voxel) {
  const double n = static_cast<double>(shape[0]) * static_cast<double>(shape[1]) * static_cast<double>(shape[2]);
  const double read = (2.0 + read_overhead_per_voxel) * n;
  // Distance map (4) + reconstruction (4) + markers (4) while markers are found; the later
  // watershed holds the distance map, the labels and at most one 4-byte queue entry per solid
  // voxel, freeing each level's queue as it drains.
  const double markers = 12.0 * n;
  return static_cast<std::uint64_t>(std::max(read, markers) + 64.0 * 1024 * 1024);
}

std::uint64_t available_memory_bytes() {
  std::uint64_t avail = 0;
  {
    std::ifstream in("/proc/meminfo");
    std::string key;
    std::uint64_t value = 0;
    std::string unit;
    while (in >> key >> value) {
      std::getline(in, unit);
      if (key == "MemAvailable:") {
        avail = value * 1024;
        break;
      }
    }
  }
  if (avail == 0) {
    const long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    if (pages > 0 && page > 0) avail = static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
  }
  // A container's limit (cgroup v2) may be tighter than the machine's free memory.
  std::ifstream max_in("/sys/fs/cgroup/memory.max"), cur_in("/sys/fs/cgroup/memory.current");
  std::string max_text;
  std::uint64_t current = 0;
  if (max_in >> max_text && max_text != "max" && cur_in >> current) {
    const std::uint64_t limit = std::strtoull(max_text.c_str(), nullptr, 10);
    if (limit > 0) {
      const std::uint64_t room = limit > current ? limit - current : 0;
      avail = avail ? std::min(avail, room) : room;
    }
  }
  return avail;
}

void check_memory(std::uint64_t needed, double memory_limit, const std::string& what) {
  const bool limited = memory_limit > 0;
  const double limit = limited ? memory_limit : static_cast<double>(available_memory_bytes());
  if (limit <= 0) return;  // the system does not say: nothing to compare with
  if (static_cast<double>(needed) > limit)
    throw IoError(cat("the volume (", what, ") needs about ", format_bytes(static_cast<double>(needed)), ", ",
                      format_bytes(limit), limited ? " allowed by segment.memory_limit" : " available",
                      "; crop the volume, or run on a machine with more memory"));
}

SegmentResult segment_image(CtImage ct, double voxel_size, const SegmentOptions& o) {
  o.check();
  Timer total;
  SegmentResult result;
  SegmentReport& rep = result.report;
  rep.shape = ct.image.shape();
  rep.voxel_size = voxel_size;
  const double n_voxels = static_cast<double>(ct.image.size());
  if (ct.image.empty()) throw IoError("the volume is empty (no voxels)");
  if (!(voxel_size > 0)) throw ConfigError(cat("voxel size must be > 0 m, got ", voxel_size));

  if (o.invert) {
    // Grains darker than the pore: flip the stored values so that solid is always the bright
    // phase; the map back to input units flips with them.
    for (auto& v : ct.image.storage()) v = static_cast<std::uint16_t>(65535 - v);
    ct.offset += 65535.0 * ct.scale;
    ct.scale = -ct.scale;
  }

  Timer stage;
  if (o.denoise == "median") {
    median_filter_slices(ct.image, o.median_size);
  } else if (o.denoise == "nlmeans") {
    const double sigma = estimate_noise_sigma(ct.image);  // stored units
    rep.noise_sigma = sigma * std::abs(ct.scale);
    const double h = o.nlmeans_h > 0 ? o.nlmeans_h / std::abs(ct.scale) : sigma;
    nlmeans_filter_slices(ct.image, std::max(h, 1.0));
  }
  if (o.denoise != "none") log::debug("denoise (", o.denoise, "): ", stage.seconds(), " s");

  // Threshold.
  stage.restart();
  const auto hist = histogram16(ct.image);
  std::uint16_t lo = 0, hi = 65535;
  while (lo < 65535 && hist[lo] == 0) ++lo;
  while (hi > 0 && hist[hi] == 0) --hi;
  if (o.threshold == "otsu") {
    rep.threshold = otsu_threshold(hist);
    if (rep.threshold < 0)
      throw IoError(cat("the volume has a single intensity (", ct.offset + ct.scale * lo,
                        "): no solid and pore phases to separate"));
  } else if (o.threshold == "value") {
    rep.threshold = stored_threshold(o.threshold_value, ct);
  } else {
    rep.threshold = porosity_threshold(hist, o.target_porosity);
  }
  rep.threshold_input = o.threshold == "value" ? o.threshold_value : input_value(rep.threshold, ct);
  rep.threshold_porosity = pore_fraction(hist, rep.threshold);
  const double lo_in = ct.offset + ct.scale * lo, hi_in = ct.offset + ct.scale * hi;
  const std::string range_text =
      cat("; the image's intensities span ", std::min(lo_in, hi_in), " to ", std::max(lo_in, hi_in));
  const std::string how = o.threshold == "value" ? cat("segment.threshold_value ", o.threshold_value)
                                                  : cat(o.threshold, " threshold ", rep.threshold_input);
  if (rep.threshold_porosity >= 1.0)
    throw IoError(cat("after thresholding (", how, ") every voxel is pore: there are no grains to segment",
                      range_text));
  if (rep.threshold_porosity <= 0.0)
    throw IoError(cat("after thresholding (", how, ") every voxel is solid: there is no pore to separate grains",
                      range_text));
  Array3<std::uint8_t> mask = binarise(ct.image, rep.threshold);
  ct.image = Array3<std::uint16_t>();  // the intensities are no longer needed
  log::debug("threshold ", rep.threshold_input, " (stored ", rep.threshold, "), porosity ",
             rep.threshold_porosity, ": ", stage.seconds(), " s");

  if (o.fill_holes) {
    stage.restart();
    rep.holes_filled = fill_holes(mask, o.connectivity);
    log::debug("filled ", rep.holes_filled, " voxels of enclosed pores: ", stage.seconds(), " s");
    if (static_cast<double>(rep.holes_filled) >= rep.threshold_porosity * n_voxels)
      throw IoError(cat("after filling enclosed pores every voxel is solid: no pore reaches the volume's faces (",
                        how, ")"));
  }

  // Distance map, in voxels (cubic voxels: the metric does not need the voxel size).
  stage.restart();
  Array3<float> distance = distance_map(mask);
  mask = Array3<std::uint8_t>();
  log::debug("distance map: ", stage.seconds(), " s");

  stage.restart();
  const double h = o.marker_h_unit == "m" ? o.marker_h / voxel_size : o.marker_h;
  Array3<std::uint32_t> labels = h_maxima_markers(distance, h, o.connectivity, &rep.markers);
  log::debug(rep.markers, " markers (h = ", h, " voxels): ", stage.seconds(), " s");

  stage.restart();
  watershed_from_markers(distance, labels, o.connectivity);
  distance = Array3<float>();
  log::debug("watershed: ", stage.seconds(), " s");

  stage.restart();
  rep.merges = merge_over_segmented(labels, rep.markers, o.merge_ratio);
  const CleanupCounts kept =
      drop_and_relabel(labels, rep.markers, static_cast<std::uint64_t>(o.min_grain_voxels), o.drop_border_grains);
  rep.dropped_small = kept.dropped_small;
  rep.dropped_border = kept.dropped_border;
  rep.grains = kept.kept;
  log::debug("merged ", rep.merges, " fragments, dropped ", rep.dropped_small, " small and ", rep.dropped_border,
             " border grains: ", stage.seconds(), " s");

  io::LabelVolume& lv = result.labels;
  lv.labels = std::move(labels);
  lv.voxel_size = voxel_size;
  lv.voxel_size_zyx = {voxel_size, voxel_size, voxel_size};
  io::count_labels(lv);
  std::uint64_t solid = 0;
  for (auto c : lv.voxel_counts) solid += c;
  rep.porosity = 1.0 - static_cast<double>(solid) / n_voxels;
  rep.seconds = total.seconds();
  return result;
}

namespace {

double resolve_voxel_size(const SegmentOptions& o, const StackSource& s) {
  if (o.voxel_size > 0) {
    if (s.voxel_size > 0 && std::abs(s.voxel_size - o.voxel_size) > 1e-9 * o.voxel_size)
      log::warn("using voxel size ", o.voxel_size, " m from the settings; ", s.path, " says ", s.voxel_size, " m");
    return o.voxel_size;
  }
  if (s.voxel_size > 0) return s.voxel_size;
  throw ConfigError(cat("no voxel size for '", s.path, "': give it in metres with --voxel-size M (e.g. ",
                        "--voxel-size 40e-6) or segment.voxel_size in a config file; only an HDF5 volume with a ",
                        "voxel_size attribute carries its own"));
}

}  // namespace

SegmentResult segment_path(const std::string& path, const SegmentOptions& o) {
  const StackSource source = probe_stack(path, o.dataset);
  const double voxel_size = resolve_voxel_size(o, source);
  check_memory(segment_peak_bytes(source.shape, source.read_overhead_per_voxel), o.memory_limit,
               cat(shape_text(source.shape), " voxels"));
  log::debug("reading ", source.describe());
  CtImage ct = read_stack(source);
  return segment_image(std::move(ct), voxel_size, o);
}

void run_segment(const SegmentOptions& o, io::Context& ctx) {
  const std::string input = ctx.inputs().at(0);
  Timer timer;
  SegmentResult r = segment_path(input, o);
  const SegmentReport& rep = r.report;
  const h5::FileInfo info = ctx.file_info(schema::kLabels.name, schema::kLabels.version);
  // Which grains the image border cuts: their shapes are incomplete (edt-build may skip them).
  const RegionGraph graph = region_graph(r.labels.labels, rep.grains, false);
  io::write_labels(ctx.output(), r.labels, info, [&](h5::Group& root) {
    h5::Group g = root.group("grains");
    std::vector<std::uint8_t> border(graph.on_border.begin() + 1, graph.on_border.end());
    g.write("on_border", border);
    root.set_attr("porosity", rep.porosity);
    root.set_attr("threshold", rep.threshold_input);
    root.set_attr("threshold_method", o.threshold);
    root.set_attr("description", "grain labels from a CT scan, made by segment (threshold, exact distance map, "
                                 "h-maxima markers, watershed, contact-ratio merge); 0 = pore");
  });
  const double seconds = timer.seconds();
  log::info(rep.grains, " grains, porosity ", cat(std::round(rep.porosity * 1e4) / 1e4), " (", o.threshold,
            " threshold ", rep.threshold_input, "), ", shape_text(rep.shape), " voxels in ",
            cat(std::round(seconds * 100) / 100), " s; wrote ", ctx.output());
}

}  // namespace idem::image
