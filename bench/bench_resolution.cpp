// bench_resolution: the time-against-error table behind edt_build.max_voxels_per_diameter (issue
// 17): real-like grains built at full resolution (the reference) and resampled to a set of target
// resolutions, with the per-grain build time.
//
//   bench_resolution LABELS.h5 [LABELS2.h5 ...] -o edt_resolution.csv [--n 40] [--sample-n 25] [--class-n 20]
//                    [--targets "16 24 32 40 48 64 80"] [--default 40] [--large-min 60]
//                    [--sample-range "20 25"] [--classes "20 40 80 160"] [--seed 17] [--repeat 1]
//                    [--grains-csv PER_GRAIN.csv]
//
// Grains: every complete label (its bounding box touches no face of the volume) of the LABELS
// files, pooled (e.g. the truth.h5 of `synth-ct -c configs/synth_real.yaml` and of large-grain
// variants of it: bench/edt_resolution.sh), by the mask's equivalent diameter in voxels,
// d = (6·voxels/π)^(1/3) (levelset::mask_voxels_per_diameter):
//   - group `large`: d ≥ --large-min (60), up to --n of them (a seeded pick when there are more);
//   - group `sample`: d in --sample-range (20-25 voxels, the size of data_samples' grains), up to
//     --sample-n;
//   - group `class_A_B` for each pair of --classes: A ≤ d < B, up to --class-n, built only at
//     target 0 and at --default (the per-grain time against grain size with and without the
//     default resampling).
// Each grain is cropped to its bounding box exactly as edt-build does (lib/levelset/src/
// edt_build.cpp) and built by levelset::build_shape with edt-build's default options (σ = 1 voxel,
// re-distancing, volume preserved, nodes at d/10) on one thread, with max_voxels_per_diameter = 0
// (the reference: full resolution) and = each target. A grain already at or below a target is not
// resampled (build_shape's rule), so its row repeats the reference's shape and time.
//
// CSV (written to OUT.part, renamed to OUT when complete), one row per (group, target), target 0 =
// the reference:
//   group,d_min,d_max,target,grains,failed,resampled,mean_mask_vpd,mean_built_vpd,mean_build_s,
//   time_ratio,volume_err_med,volume_err_p90,inertia_err_med,inertia_err_p90,krumbein_abs_med,
//   krumbein_abs_p90,wadell_abs_med,wadell_abs_p90,roundness_abs_med,roundness_abs_p90,nodes_mean,
//   volume_shift_vox_med
// mean_mask_vpd: mean d of the masks (voxels); mean_built_vpd: mean d / resample_factor, the
// resolution the level set was built at; mean_build_s: mean build_shape wall time per grain (s,
// best of --repeat); time_ratio: that over the reference's mean on the same grains; errors are
// against the same grain's reference: |relative| for the volume and the largest principal inertia
// (principal_inertia[2]), absolute differences for Krumbein and Wadell sphericity and Wadell
// roundness (dimensionless, 0-1); _med the median and _p90 the 90th percentile over the grains
// (nearest rank); nodes_mean: surface nodes per grain; volume_shift_vox_med: the median
// |GrainShape::volume_shift| in voxels of the mask (the constant the volume preservation adds
// to φ; the volume itself is held to the fine mask's at every target, so volume_err only shows
// the residual of that shift). A build that throws is counted in `failed` and left out of the statistics (its
// message goes to stderr). --grains-csv also writes one row per (grain, target) built:
// input,id,mask_vpd,target,ok,resample_factor,build_s,volume_m3,inertia_max,krumbein,wadell,
// roundness,nodes,volume_shift_vox (input: the index of its LABELS file).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "idem/core/error.hpp"
#include "idem/core/parallel.hpp"
#include "idem/core/random.hpp"
#include "idem/core/timer.hpp"
#include "idem/io/labels_file.hpp"
#include "idem/levelset/grain_shape.hpp"

using namespace idem;

namespace {

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  std::istringstream in(s);
  double x;
  while (in >> x) v.push_back(x);
  return v;
}

struct Box {
  long lo[3] = {-1, -1, -1}, hi[3] = {-1, -1, -1};  // z, y, x inclusive
  std::uint64_t count = 0;
};

struct Result {
  bool ok = false;
  double seconds = 0, volume = 0, inertia = 0, krumbein = 0, wadell = 0, roundness = 0;
  double resample_factor = 1, mask_vpd = 0, shift_vox = 0;
  size_t nodes = 0;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  size_t k = static_cast<size_t>(std::ceil(q * v.size()));  // nearest rank
  k = std::min(std::max<size_t>(k, 1), v.size());
  return v[k - 1];
}

// A seeded pick of up to n of `items` (Fisher-Yates with idem's own generator: the same on any
// standard library), returned in ascending order.
std::vector<size_t> pick(std::vector<size_t> items, size_t n, std::uint64_t seed) {
  if (items.size() > n) {
    for (size_t i = 0; i < n; ++i) {
      const size_t j = i + hash64(seed, i) % (items.size() - i);
      std::swap(items[i], items[j]);
    }
    items.resize(n);
  }
  std::sort(items.begin(), items.end());
  return items;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> labels_paths;
  std::string out_path, grains_csv, targets_s = "16 24 32 40 48 64 80", sample_range_s = "20 25",
                                     classes_s = "20 40 80 160";
  size_t n_large = 40, n_sample = 25, n_class = 20;
  double default_target = 40, large_min = 60;
  long seed = 17;
  int repeat = 1;
  for (int i = 1; i < argc; ++i) {
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_resolution: %s needs a value\n", argv[i]);
        std::exit(1);
      }
      return argv[++i];
    };
    const std::string a = argv[i];
    if (a == "-o") out_path = next();
    else if (a == "--grains-csv") grains_csv = next();
    else if (a == "--n") n_large = std::stoul(next());
    else if (a == "--sample-n") n_sample = std::stoul(next());
    else if (a == "--class-n") n_class = std::stoul(next());
    else if (a == "--targets") targets_s = next();
    else if (a == "--default") default_target = std::stod(next());
    else if (a == "--large-min") large_min = std::stod(next());
    else if (a == "--sample-range") sample_range_s = next();
    else if (a == "--classes") classes_s = next();
    else if (a == "--seed") seed = std::stol(next());
    else if (a == "--repeat") repeat = std::max(1, std::stoi(next()));
    else if (!a.empty() && a[0] != '-') labels_paths.push_back(a);
    else {
      std::fprintf(stderr,
                   "usage: bench_resolution LABELS.h5 [LABELS2.h5 ...] -o OUT.csv [--n 40] [--sample-n 25] [--class-n 20] "
                   "[--targets \"16 24 32 40 48 64 80\"] [--default 40] [--large-min 60] [--sample-range \"20 25\"] "
                   "[--classes \"20 40 80 160\"] [--seed 17] [--repeat 1] [--grains-csv PER_GRAIN.csv]\n");
      return 1;
    }
  }
  if (labels_paths.empty() || out_path.empty()) {
    std::fprintf(stderr, "bench_resolution: LABELS.h5 (one or more) and -o OUT.csv are required\n");
    return 1;
  }
  const std::vector<double> targets = parse_list(targets_s), sample_range = parse_list(sample_range_s),
                            classes = parse_list(classes_s);
  if (sample_range.size() != 2 || classes.size() < 2) {
    std::fprintf(stderr, "bench_resolution: --sample-range needs two numbers, --classes at least two\n");
    return 1;
  }
  set_thread_count(1);

  // Every input's labels, bounding boxes and voxel counts; a grain is (input, row).
  struct Source {
    io::LabelVolume v;
    std::vector<Box> box;
    std::vector<double> dvox;
  };
  std::vector<Source> src(labels_paths.size());
  struct Grain {
    size_t s, r;
  };
  std::vector<Grain> grains;  // the complete ones
  for (size_t si = 0; si < labels_paths.size(); ++si) {
    Source& S = src[si];
    S.v = io::read_labels(labels_paths[si]);
    const io::LabelVolume& v = S.v;
    const auto shape = v.labels.shape();
    std::map<std::uint32_t, size_t> row_of;
    for (size_t r = 0; r < v.ids.size(); ++r) row_of[v.ids[r]] = r;
    S.box.assign(v.ids.size(), Box());
    S.dvox.assign(v.ids.size(), 0);
    for (size_t z = 0; z < shape[0]; ++z)
      for (size_t y = 0; y < shape[1]; ++y)
        for (size_t x = 0; x < shape[2]; ++x) {
          const std::uint32_t l = v.labels(z, y, x);
          if (!l) continue;
          Box& b = S.box[row_of.at(l)];
          const long c[3] = {static_cast<long>(z), static_cast<long>(y), static_cast<long>(x)};
          if (b.count++ == 0)
            for (int k = 0; k < 3; ++k) b.lo[k] = b.hi[k] = c[k];
          for (int k = 0; k < 3; ++k) {
            b.lo[k] = std::min(b.lo[k], c[k]);
            b.hi[k] = std::max(b.hi[k], c[k]);
          }
        }
    size_t border = 0, complete = 0, large = 0;
    for (size_t r = 0; r < v.ids.size(); ++r) {
      const Box& b = S.box[r];
      if (b.count == 0) continue;
      S.dvox[r] = levelset::mask_voxels_per_diameter(b.count, v.voxel_size_zyx);
      const bool edge = b.lo[0] == 0 || b.lo[1] == 0 || b.lo[2] == 0 || b.hi[0] + 1 == static_cast<long>(shape[0]) ||
                        b.hi[1] + 1 == static_cast<long>(shape[1]) || b.hi[2] + 1 == static_cast<long>(shape[2]);
      if (edge) {
        ++border;
        continue;
      }
      grains.push_back({si, r});
      ++complete;
      large += S.dvox[r] >= large_min;
    }
    std::fprintf(stderr, "bench_resolution: %s: %zu labels, %zu complete (%zu of them >= %g voxels across), %zu on the border; voxel %g m\n",
                 labels_paths[si].c_str(), v.ids.size(), complete, large, large_min, border, v.voxel_size_zyx[0]);
  }
  auto in_range = [&](double lo, double hi) {
    std::vector<size_t> s;
    for (size_t g = 0; g < grains.size(); ++g) {
      const double d = src[grains[g].s].dvox[grains[g].r];
      if (d >= lo && d < hi) s.push_back(g);
    }
    return s;
  };

  struct Group {
    std::string name;
    double lo, hi;
    std::vector<size_t> rows;
    std::vector<double> targets;  // 0 first
  };
  std::vector<Group> groups;
  std::vector<double> all_targets = {0};
  for (double t : targets) all_targets.push_back(t);
  groups.push_back({"sample", sample_range[0], sample_range[1],
                    pick(in_range(sample_range[0], sample_range[1]), n_sample, hash64(seed, 1)), all_targets});
  groups.push_back({"large", large_min, 1e9, pick(in_range(large_min, 1e9), n_large, hash64(seed, 2)), all_targets});
  for (size_t c = 0; c + 1 < classes.size(); ++c) {
    char name[64];
    std::snprintf(name, sizeof name, "class_%g_%g", classes[c], classes[c + 1]);
    groups.push_back({name, classes[c], classes[c + 1], pick(in_range(classes[c], classes[c + 1]), n_class,
                                                             hash64(seed, 3, c)),
                      {0, default_target}});
  }
  for (const Group& g : groups) std::fprintf(stderr, "  group %s: %zu grains\n", g.name.c_str(), g.rows.size());

  // Every (grain, target) built once, shared by the groups that hold it.
  std::map<std::pair<size_t, double>, Result> cache;
  FILE* per_grain = nullptr;
  if (!grains_csv.empty()) {
    per_grain = std::fopen((grains_csv + ".part").c_str(), "w");
    if (!per_grain) {
      std::fprintf(stderr, "bench_resolution: cannot write %s.part\n", grains_csv.c_str());
      return 1;
    }
    std::fprintf(per_grain, "input,id,mask_vpd,target,ok,resample_factor,build_s,volume_m3,inertia_max,krumbein,wadell,"
                            "roundness,nodes,volume_shift_vox\n");
  }
  auto build = [&](size_t g, double target) -> const Result& {
    auto key = std::make_pair(g, target);
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    Result res;
    const Source& S = src[grains[g].s];
    const size_t r = grains[g].r;
    const io::LabelVolume& v = S.v;
    const std::array<double, 3> spacing = v.voxel_size_zyx;
    const std::vector<double>& dvox = S.dvox;
    const Box& b = S.box[r];
    const std::uint32_t id = v.ids[r];
    Array3<std::uint8_t> mask(b.hi[0] - b.lo[0] + 1, b.hi[1] - b.lo[1] + 1, b.hi[2] - b.lo[2] + 1, 0);
    for (long z = b.lo[0]; z <= b.hi[0]; ++z)
      for (long y = b.lo[1]; y <= b.hi[1]; ++y)
        for (long x = b.lo[2]; x <= b.hi[2]; ++x) mask(z - b.lo[0], y - b.lo[1], x - b.lo[2]) = v.labels(z, y, x) == id;
    const Eigen::Vector3d origin(b.lo[2] * spacing[2], b.lo[1] * spacing[1], b.lo[0] * spacing[0]);
    levelset::ShapeOptions o;  // edt-build's defaults (EdtBuildOptions::shape_options)
    o.max_voxels_per_diameter = target;
    o.seed = hash64(0, id);
    res.mask_vpd = dvox[r];
    try {
      double best = 1e300;
      levelset::GrainShape s;
      for (int k = 0; k < repeat; ++k) {
        Timer t;
        s = levelset::build_shape(mask, spacing, o, origin);
        best = std::min(best, t.seconds());
      }
      res.ok = true;
      res.seconds = best;
      res.volume = s.volume;
      res.inertia = s.principal_inertia[2];
      res.krumbein = s.morphology.sphericity_krumbein;
      res.wadell = s.morphology.sphericity_wadell;
      res.roundness = s.morphology.roundness_wadell;
      res.resample_factor = s.resample_factor;
      res.nodes = s.nodes.position.size();
      res.shift_vox = std::fabs(s.volume_shift) / std::min({spacing[0], spacing[1], spacing[2]});
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_resolution: grain %u (%llu voxels, d = %.1f voxels) at target %g failed: %s\n", id,
                   static_cast<unsigned long long>(b.count), dvox[r], target, e.what());
    }
    std::fprintf(stderr, "  input %zu grain %u d %.1f target %g: %.3f s%s\n", grains[g].s, id, dvox[r], target, res.seconds,
                 res.ok ? "" : " FAILED");
    if (per_grain)
      std::fprintf(per_grain, "%zu,%u,%.3f,%g,%d,%.4f,%.4g,%.6e,%.6e,%.5f,%.5f,%.5f,%zu,%.4f\n", grains[g].s, id, dvox[r],
                   target, res.ok ? 1 : 0, res.resample_factor, res.seconds, res.volume, res.inertia, res.krumbein,
                   res.wadell, res.roundness, res.nodes, res.shift_vox);
    return cache.emplace(key, res).first->second;
  };

  const std::string part = out_path + ".part";
  FILE* f = std::fopen(part.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "bench_resolution: cannot write %s\n", part.c_str());
    return 1;
  }
  std::fprintf(f,
               "group,d_min,d_max,target,grains,failed,resampled,mean_mask_vpd,mean_built_vpd,mean_build_s,time_ratio,"
               "volume_err_med,volume_err_p90,inertia_err_med,inertia_err_p90,krumbein_abs_med,krumbein_abs_p90,"
               "wadell_abs_med,wadell_abs_p90,roundness_abs_med,roundness_abs_p90,nodes_mean,volume_shift_vox_med\n");
  for (const Group& g : groups) {
    for (size_t r : g.rows) build(r, 0);
    for (double target : g.targets) {
      size_t n = 0, failed = 0, resampled = 0;
      double mask_vpd = 0, built_vpd = 0, secs = 0, ref_secs = 0, nodes = 0;
      std::vector<double> ev, ei, ek, ew, er, es;
      for (size_t r : g.rows) {
        const Result& ref = build(r, 0);
        const Result& res = build(r, target);
        if (!ref.ok || !res.ok) {
          ++failed;
          continue;
        }
        ++n;
        resampled += res.resample_factor > 1;
        mask_vpd += res.mask_vpd;
        built_vpd += res.mask_vpd / res.resample_factor;
        secs += res.seconds;
        ref_secs += ref.seconds;
        nodes += res.nodes;
        ev.push_back(std::fabs(res.volume / ref.volume - 1));
        ei.push_back(std::fabs(res.inertia / ref.inertia - 1));
        ek.push_back(std::fabs(res.krumbein - ref.krumbein));
        ew.push_back(std::fabs(res.wadell - ref.wadell));
        er.push_back(std::fabs(res.roundness - ref.roundness));
        es.push_back(res.shift_vox);
      }
      const double dn = n ? static_cast<double>(n) : NAN;
      std::fprintf(f, "%s,%g,%s,%g,%zu,%zu,%zu,%.2f,%.2f,%.4g,%.4g,%.3e,%.3e,%.3e,%.3e,%.3e,%.3e,%.3e,%.3e,%.3e,%.3e,%.1f,%.3f\n",
                   g.name.c_str(), g.lo, g.hi >= 1e9 ? "" : std::to_string(static_cast<long>(g.hi)).c_str(), target, n,
                   failed, resampled, mask_vpd / dn, built_vpd / dn, secs / dn, ref_secs > 0 ? secs / ref_secs : NAN,
                   quantile(ev, 0.5), quantile(ev, 0.9), quantile(ei, 0.5), quantile(ei, 0.9), quantile(ek, 0.5),
                   quantile(ek, 0.9), quantile(ew, 0.5), quantile(ew, 0.9), quantile(er, 0.5), quantile(er, 0.9),
                   nodes / dn, quantile(es, 0.5));
      std::fflush(f);
    }
  }
  if (std::fclose(f) != 0) {
    std::fprintf(stderr, "bench_resolution: writing %s failed\n", part.c_str());
    return 1;
  }
  std::filesystem::rename(part, out_path);
  if (per_grain) {
    std::fclose(per_grain);
    std::filesystem::rename(grains_csv + ".part", grains_csv);
  }
  std::fprintf(stderr, "bench_resolution: wrote %s\n", out_path.c_str());
  return 0;
}
