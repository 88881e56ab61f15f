#include "idem/levelset/edt_build.hpp"

#include <tbb/parallel_for.h>

#include "idem/core/parallel.hpp"

#include <algorithm>
#include <filesystem>
#include <unordered_map>

#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/progress.hpp"
#include "idem/core/random.hpp"
#include "idem/core/strings.hpp"
#include "idem/core/timer.hpp"
#include "idem/io/grains_file.hpp"
#include "idem/io/labels_file.hpp"
#include "idem/io/tool.hpp"
#include "idem/io/vdb.hpp"
#include "idem/levelset/grain_io.hpp"
#include "idem/levelset/size_distribution.hpp"

namespace idem::levelset {

using config::Range;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

const config::OptionTable<EdtBuildOptions>& EdtBuildOptions::options() {
  using O = EdtBuildOptions;
  const config::OptionTable<ShapeOptions>& shape = ShapeOptions::options();
  static const config::OptionTable<O> table{{
      {"smoothing", &O::smoothing, shape.spec("smoothing")},
      {"redistance", &O::redistance, shape.spec("redistance")},
      {"node_spacing", &O::node_spacing, shape.spec("node_spacing")},
      {"heaviside_width", &O::heaviside_width, shape.spec("heaviside_width")},
      {"second_order_mass", &O::second_order_mass, shape.spec("second_order_mass")},
      {"preserve_volume", &O::preserve_volume, shape.spec("preserve_volume")},
      {"narrow_band", &O::narrow_band, shape.spec("band")},
      {"min_voxels", &O::min_voxels, {"voxels", Range::closed(8, 1e12), "grains with fewer voxels are skipped"}},
      {"min_diameter", &O::min_diameter,
       {"m", Range::at_least(0), "grains with a smaller equivalent diameter are skipped; 0: off"}},
      {"min_diameter_relative", &O::min_diameter_relative,
       {"", Range::closed(0, 1), "grains below this fraction of the median equivalent diameter are skipped; 0: off"}},
      config::choice("border", &O::border,
                     config::names({{"flag", "keep them, flagged in grains/touches_edge"}, {"drop", "skip them"}}),
                     {"", {}, "grains cut by the scan's border"}),
      {"strict", &O::strict, {"", {}, "a grain that cannot be built fails the run (exit 3) instead of being skipped"}},
      {"max_voxels_per_diameter", &O::max_voxels_per_diameter, shape.spec("max_voxels_per_diameter")},
      {"samples_per_node", &O::samples_per_node, shape.spec("samples_per_node")},
      {"relax_iterations", &O::relax_iterations, shape.spec("relax_iterations")},
      {"curvature_scale", &O::curvature_scale, shape.spec("curvature_scale")},
      {"corner_margin", &O::corner_margin, shape.spec("corner_margin")},
      {"seed", &O::seed, {"", Range::at_least(0), "node sampling seed, mixed with each grain id"}},
  }};
  return table;
}

void EdtBuildOptions::read(config::Section& root) {
  config::Section s = root.section("edt_build", "grain labels to level sets, nodes and mass properties");
  options().read(s, *this);
}

void EdtBuildOptions::check() const { options().check(*this, "edt_build"); }

ShapeOptions EdtBuildOptions::shape_options(std::uint32_t id) const {
  ShapeOptions o;
  o.smoothing = smoothing;
  o.redistance = redistance;
  o.node_spacing = node_spacing;
  o.heaviside_width = heaviside_width;
  o.second_order_mass = second_order_mass;
  o.preserve_volume = preserve_volume;
  o.band = narrow_band;
  o.nodes.samples_per_node = samples_per_node;
  o.nodes.relax_iterations = relax_iterations;
  o.curvature_scale = curvature_scale;
  o.corner_margin = corner_margin;
  o.max_voxels_per_diameter = max_voxels_per_diameter;
  o.seed = hash64(static_cast<std::uint64_t>(seed), id);
  return o;
}

namespace {

struct Box {
  long lo[3] = {-1, -1, -1}, hi[3] = {-1, -1, -1};  // z, y, x (inclusive)
  std::uint64_t count = 0;
};

std::string list_ids(const std::vector<std::uint32_t>& ids, size_t max = 12) {
  std::string s;
  for (size_t i = 0; i < ids.size() && i < max; ++i) s += (i ? ", " : "") + std::to_string(ids[i]);
  if (ids.size() > max) s += cat(", ... (", ids.size() - max, " more)");
  return s;
}

}  // namespace

EdtBuildReport edt_build(const EdtBuildOptions& opt, const std::string& labels_path, const std::string& grains_path,
                         const h5::FileInfo& info) {
  opt.check();
  EdtBuildReport report;
  io::LabelVolume v = io::read_labels(labels_path);
  const auto shape = v.labels.shape();
  report.label_voxels = v.labels.size();
  if (v.ids.empty() || v.labels.empty())
    throw SchemaError(cat(labels_path, ": holds no grains (/grains/id is empty); nothing to build"));

  // One pass over the volume: each grain's bounding box and voxel count.
  std::unordered_map<std::uint32_t, size_t> row_of;
  row_of.reserve(v.ids.size() * 2);
  for (size_t r = 0; r < v.ids.size(); ++r)
    if (!row_of.emplace(v.ids[r], r).second) throw SchemaError(cat(labels_path, ": grain id ", v.ids[r], " is listed twice"));
  std::vector<Box> box(v.ids.size());
  {
    std::uint32_t last = 0;
    size_t last_row = 0;
    for (size_t z = 0; z < shape[0]; ++z)
      for (size_t y = 0; y < shape[1]; ++y) {
        const std::uint32_t* row = v.labels.data() + v.labels.index(z, y, 0);
        for (size_t x = 0; x < shape[2]; ++x) {
          const std::uint32_t l = row[x];
          if (!l) continue;
          if (l != last) {
            auto it = row_of.find(l);
            if (it == row_of.end())
              throw SchemaError(cat(labels_path, ": label ", l, " at voxel (z ", z, ", y ", y, ", x ", x,
                                    ") is not in /grains/id"));
            last = l;
            last_row = it->second;
          }
          Box& b = box[last_row];
          const long c[3] = {static_cast<long>(z), static_cast<long>(y), static_cast<long>(x)};
          if (b.count++ == 0)
            for (int a = 0; a < 3; ++a) b.lo[a] = b.hi[a] = c[a];
          for (int a = 0; a < 3; ++a) {
            b.lo[a] = std::min(b.lo[a], c[a]);
            b.hi[a] = std::max(b.hi[a], c[a]);
          }
        }
      }
  }
  const std::array<double, 3> spacing = v.voxel_size_zyx;
  const double voxel_volume = spacing[0] * spacing[1] * spacing[2];
  auto mask_diameter = [&](std::uint64_t voxels) { return std::cbrt(6.0 * voxels * voxel_volume / kPi); };
  auto on_border = [&](const Box& b) {
    return b.lo[0] == 0 || b.lo[1] == 0 || b.lo[2] == 0 || b.hi[0] + 1 == static_cast<long>(shape[0]) ||
           b.hi[1] + 1 == static_cast<long>(shape[1]) || b.hi[2] + 1 == static_cast<long>(shape[2]);
  };

  // The size rules, on every label present.
  std::vector<double> present_d;
  for (size_t r = 0; r < v.ids.size(); ++r) {
    if (box[r].count != v.voxel_counts[r] && box[r].count != 0)
      throw SchemaError(cat(labels_path, ": /grains/voxel_count says grain ", v.ids[r], " has ", v.voxel_counts[r],
                            " voxels but /labels holds ", box[r].count));
    if (box[r].count) present_d.push_back(mask_diameter(box[r].count));
  }
  double median_d = 0;
  if (!present_d.empty()) {
    std::nth_element(present_d.begin(), present_d.begin() + present_d.size() / 2, present_d.end());
    median_d = present_d[present_d.size() / 2];
  }
  std::vector<std::string> reason(v.ids.size());  // "" = to build
  std::vector<size_t> todo;
  std::vector<std::uint32_t> absent;
  for (size_t r = 0; r < v.ids.size(); ++r) {
    const std::uint64_t n = box[r].count;
    const double d = mask_diameter(n);
    if (n == 0) {
      absent.push_back(v.ids[r]);
      reason[r] = "absent from /labels";
    } else if (n < static_cast<std::uint64_t>(opt.min_voxels)) {
      reason[r] = cat("fewer than min_voxels (", opt.min_voxels, ")");
      ++report.skipped_small;
    } else if (opt.min_diameter > 0 && d < opt.min_diameter) {
      reason[r] = cat("below min_diameter (", opt.min_diameter, " m)");
      ++report.skipped_small;
    } else if (opt.min_diameter_relative > 0 && d < opt.min_diameter_relative * median_d) {
      reason[r] = cat("below min_diameter_relative (", opt.min_diameter_relative, " of the median ", median_d, " m)");
      ++report.skipped_small;
    } else if (opt.border == "drop" && on_border(box[r])) {
      reason[r] = "cut by the scan's border";
      ++report.skipped_border;
    } else {
      todo.push_back(r);
    }
  }
  if (!absent.empty())
    log::warn("grains listed in /grains/id but absent from /labels, skipped: ", list_ids(absent));
  if (todo.empty())
    throw SchemaError(cat(labels_path, ": no grain passes the size rules (edt_build.min_voxels ", opt.min_voxels,
                          ", min_diameter ", opt.min_diameter, " m, min_diameter_relative ", opt.min_diameter_relative,
                          ", border ", opt.border, "); nothing to build"));

  const std::string vdb_path = io::level_set_path(grains_path);
  if (vdb_path == grains_path)
    throw UsageError(cat("output '", grains_path, "' must not end in .vdb (the level sets go to a .vdb beside it)"));
  // Fail now, not after the build, when an output name is taken by a folder.
  for (const std::string& p : {grains_path, vdb_path}) {
    std::error_code ec;
    if (std::filesystem::is_directory(p, ec)) throw IoError(cat("cannot write '", p, "': it is a folder"));
  }
  io::LevelSetWriter writer(vdb_path, opt.narrow_band, todo.size());
  std::vector<GrainShape> shapes(todo.size());
  std::vector<std::string> failure(todo.size());  // "" = built
  Timer timer;
  Progress progress("edt-build", static_cast<std::int64_t>(todo.size()), "grains");
  // Largest grains first, so that a few large ones do not finish alone at the end of the run
  // (longest-processing-time order); each grain keeps its slot, so the files do not change.
  std::vector<size_t> by_size(todo.size());
  for (size_t t = 0; t < todo.size(); ++t) by_size[t] = t;
  std::stable_sort(by_size.begin(), by_size.end(),
                   [&](size_t a, size_t b) { return box[todo[a]].count > box[todo[b]].count; });
  tbb::parallel_for(tbb::blocked_range<size_t>(0, todo.size(), 1), [&](const tbb::blocked_range<size_t>& range) {
    for (size_t k = range.begin(); k < range.end(); ++k) {
      const size_t t = by_size[k];
      const size_t r = todo[t];
      const std::uint32_t id = v.ids[r];
      const Box& b = box[r];
      try {
        Array3<std::uint8_t> mask(b.hi[0] - b.lo[0] + 1, b.hi[1] - b.lo[1] + 1, b.hi[2] - b.lo[2] + 1, 0);
        for (long z = b.lo[0]; z <= b.hi[0]; ++z)
          for (long y = b.lo[1]; y <= b.hi[1]; ++y) {
            const std::uint32_t* row = v.labels.data() + v.labels.index(z, y, 0);
            std::uint8_t* out = mask.data() + mask.index(z - b.lo[0], y - b.lo[1], 0);
            for (long x = b.lo[2]; x <= b.hi[2]; ++x) out[x - b.lo[2]] = row[x] == id;
          }
        const double hmin = std::min({spacing[0], spacing[1], spacing[2]});
        const Eigen::Vector3d origin(b.lo[2] * (spacing[2] / hmin), b.lo[1] * (spacing[1] / hmin),
                                     b.lo[0] * (spacing[0] / hmin));  // voxels
        run_isolated([&] { shapes[t] = build_shape_in_voxels(mask, spacing, opt.shape_options(id), origin); });
        writer.set(t, to_dense(shapes[t].phi, id));
        shapes[t].phi = Grid();  // the dense level set now lives in the writer, as a narrow band
      } catch (const NumericalError& e) {
        failure[t] = e.what();
      } catch (const std::bad_alloc&) {
        failure[t] = "out of memory while building it";
      }
      if (!failure[t].empty()) {
        if (opt.strict)
          throw NumericalError(cat("grain ", id, " (", b.count, " voxels, d = ", mask_diameter(b.count),
                                   " m): ", failure[t], " (edt_build.strict is on; turn it off to skip such grains)"));
        shapes[t] = GrainShape();
      }
      progress.advance();
    }
  });
  progress.finish();
  report.seconds = timer.seconds();
  for (size_t t = 0; t < todo.size(); ++t)
    if (!failure[t].empty()) {
      const size_t r = todo[t];
      reason[r] = "build failed: " + failure[t];
      ++report.failed;
      log::warn("grain ", v.ids[r], " (", box[r].count, " voxels) skipped: ", failure[t]);
    }
  report.skipped = report.skipped_small + report.skipped_border + report.failed + absent.size();
  if (report.failed == todo.size())
    throw NumericalError(cat(labels_path, ": every grain failed to build (first: grain ", v.ids[todo[0]], ": ",
                             failure[0], ")"));

  io::GrainTable table;
  const size_t built = todo.size() - report.failed;
  for (size_t t = 0; t < todo.size(); ++t) {
    if (!failure[t].empty()) continue;
    const GrainShape& s = shapes[t];
    const size_t r = todo[t];
    append_row(table, s, v.ids[r]);
    table.voxel_count.push_back(box[r].count);
    table.touches_edge.push_back(on_border(box[r]) ? 1 : 0);
    table.level_set_spacing.push_back(s.resample_factor * std::min({spacing[0], spacing[1], spacing[2]}));
    table.resample_factor.push_back(s.resample_factor);
    table.volume_shift.push_back(s.volume_shift);
    report.resampled += s.resample_factor > 1;
    report.grain_voxels += box[r].count;
    report.mean_sphericity_krumbein += s.morphology.sphericity_krumbein / built;
    report.mean_sphericity_wadell += s.morphology.sphericity_wadell / built;
    report.mean_roundness_wadell += s.morphology.roundness_wadell / built;
  }
  for (size_t r = 0; r < v.ids.size(); ++r)
    if (!reason[r].empty()) {
      table.skipped_id.push_back(v.ids[r]);
      table.skipped_voxel_count.push_back(box[r].count);
      table.skipped_reason.push_back(reason[r]);
    }
  report.grains = built;
  report.nodes = table.node_position.size();
  {
    SizeDistribution sd;
    for (size_t r = 0; r < v.ids.size(); ++r) {
      if (box[r].count == 0) continue;
      sd.id.push_back(v.ids[r]);
      sd.voxel_count.push_back(box[r].count);
      sd.diameter.push_back(mask_diameter(box[r].count));
      sd.touches_edge.push_back(on_border(box[r]));
      sd.reason.push_back(reason[r]);
    }
    sd.voxel_size = std::min({spacing[0], spacing[1], spacing[2]});
    const SizeSummary sum = summarise(sd);
    report.d10 = sum.d10;
    report.d50 = sum.d50;
    report.d90 = sum.d90;
    report.sizes_csv = sizes_path(grains_path, ".csv");
    report.sizes_png = sizes_path(grains_path, ".png");
    write_size_csv(report.sizes_csv, sd);
    try {
      write_size_plot(report.sizes_png, sd, sum);
    } catch (const IoError& e) {
      log::warn("no size-distribution figure: ", e.what());
      report.sizes_png.clear();
    }
  }

  // Write both under temporary names, then rename both.
  h5::File file = io::create_grains_file(grains_path, table, info);
  h5::Group& root = file.root();
  root.set_attr("voxel_size_zyx", std::vector<double>(spacing.begin(), spacing.end()));
  root.set_attr("mean_sphericity_krumbein", report.mean_sphericity_krumbein);
  root.set_attr("mean_sphericity_wadell", report.mean_sphericity_wadell);
  root.set_attr("mean_roundness_wadell", report.mean_roundness_wadell);
  root.set_attr("skipped_grains", static_cast<long>(report.skipped));
  root.set_attr("size_rules", cat("min_voxels ", opt.min_voxels, ", min_diameter ", opt.min_diameter,
                                  " m, min_diameter_relative ", opt.min_diameter_relative, " (median ", median_d,
                                  " m), border ", opt.border));
  root.set_attr("narrow_band", opt.narrow_band * std::min({spacing[0], spacing[1], spacing[2]}));
  writer.set_metadata("creator", info.creator);
  writer.set_metadata("grains_h5", std::filesystem::path(grains_path).filename().string());
  writer.set_metadata("description", "level sets of idem/grains: one FloatGrid per grain (grain_<id>), phi in voxels of "
                                     "idem_spacing m (grid metadata), "
                                     "negative inside, world space = the grain's body frame");
  writer.write();
  writer.commit();
  try {
    file.commit();
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(vdb_path, ec);  // never leave one of the pair alone
    throw;
  }
  return report;
}

EdtBuildReport run_edt_build(const EdtBuildOptions& options, io::Context& ctx) {
  const std::string in = ctx.inputs().at(0);
  const std::string out = ctx.output();
  const EdtBuildReport r = edt_build(options, in, out, ctx.file_info("", ""));
  log::info("wrote ", out, " and ", io::level_set_path(out), ": ", r.grains, " grains, ", r.nodes, " surface nodes, ",
            r.skipped, " skipped (", r.skipped_small, " by the size rules, ", r.skipped_border, " on the border, ",
            r.failed, " failed to build; grains.h5 /skipped lists them); ", r.resampled,
            " resampled; mean sphericity Krumbein ", r.mean_sphericity_krumbein, ", Wadell ", r.mean_sphericity_wadell,
            ", mean roundness ", r.mean_roundness_wadell);
  log::info("sizes of the grains built: d10 ", r.d10, " m, d50 ", r.d50, " m, d90 ", r.d90, " m (by volume); ",
            r.sizes_csv, ", ", r.sizes_png);
  log::info("built in ", r.seconds, " s: ", r.grains / r.seconds, " grains/s, ", r.label_voxels / r.seconds / 1e6,
            " M label voxels/s, ", r.grain_voxels / r.seconds / 1e6, " M grain voxels/s");
  return r;
}

}  // namespace idem::levelset
