#include "idem/assembly/column.hpp"

#include <tbb/parallel_for.h>

#include "idem/core/parallel.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "idem/assembly/morph.hpp"
#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/progress.hpp"
#include "idem/core/random.hpp"
#include "idem/core/strings.hpp"
#include "idem/io/atomic_output.hpp"
#include "idem/io/tool.hpp"
#include "idem/io/vdb.hpp"
#include "idem/levelset/grain_io.hpp"
#include "idem/levelset/grain_shape.hpp"

namespace idem::assembly {

namespace fs = std::filesystem;
using config::Range;

const config::OptionTable<AssembleOptions>& AssembleOptions::options() {
  using O = AssembleOptions;
  const config::OptionTable<levelset::ShapeOptions>& shape = levelset::ShapeOptions::options();
  static const config::OptionTable<O> table{
      {
          {"seed", &O::seed, {"", Range::at_least(0), "grain selection and orientation seed"}},
          {"columns", &O::columns, {"", Range::closed(1, 1000), "grains along x"}},
          {"layers", &O::layers, {"", Range::closed(1, 10000), "grains along z"}},
          {"mean_diameter", &O::mean_diameter, {"m", Range::positive(), "mean equivalent diameter after scaling"}},
          {"clearance", &O::clearance, {"", Range::closed(0, 2), "cell = (1 + clearance) x the largest bounding diameter"}},
          {"channel_gap", &O::channel_gap,
           {"d", Range::non_negative(),
            "gap between the side walls, in mean diameters; 0: (1 + clearance) x the widest grain across"}},
          {"members", &O::members, {"", Range::closed(2, 100), "length of the morphology series"}},
          {"morphologies", &O::morphologies, {"", Range::at_least(1), "members to write; empty: all"}},
          {"blend_exponent", &O::blend_exponent, {"", Range::positive(), "t_k = ((k-1)/(members-1))^p"}},
          {"complete_grains_only", &O::complete_grains_only, {"", {}, "skip grains cut by the scan's edge"}},
          {"min_voxels", &O::min_voxels,
           {"voxels", Range::at_least(0), "smaller grains (dust) are never picked and do not set the reference diameter"}},
          {"band_min", &O::band_min,
           {"d_ref", Range::closed(0, 1),
            "smallest equivalent diameter picked, x the median of the complete grains above min_voxels"}},
          {"band_max", &O::band_max,
           {"d_ref", Range::at_least(1),
            "largest equivalent diameter picked, x the median of the complete grains above min_voxels"}},
          {"min_distinct", &O::min_distinct,
           {"", Range::at_least(1), "fewer eligible grains than this: drop the band, then the floor, then the edge rule"}},
          {"strict", &O::strict, {"", {}, "a grain whose morph fails is an error (exit 3) instead of being dropped"}},
          {"friction_irregular", &O::friction_irregular, {"", Range::non_negative(), "friction of M01"}},
          {"friction_spheres", &O::friction_spheres, {"", Range::non_negative(), "friction of the last member"}},
          {"density", &O::density, {"kg/m^3", Range::positive(), "grain density"}},
          {"normal_stiffness", &O::normal_stiffness, {"N/m", Range::positive(), "k_n per contact node"}},
          {"poisson_ratio", &O::poisson_ratio, {"", Range::closed(0, 0.5), "k_s = k_n / (2(1+nu))"}},
          {"global_damping", &O::global_damping, {"1/s", Range::non_negative(), "global damping of the collapses"}},
          {"smoothing", &O::smoothing, shape.spec("smoothing").with_doc("Gaussian sigma for the morphed members")},
          {"node_spacing", &O::node_spacing, shape.spec("node_spacing").with_doc("surface node spacing")},
      },
      {
          {"morphologies", [](const O& o) -> std::string {
             for (int m : o.morphologies)
               if (m > o.members) return cat("member ", m, " is beyond the series length ", o.members);
             return "";
           }},
      }};
  return table;
}

void AssembleOptions::read(config::Section& root) {
  config::Section s = root.section("assemble", "the collapse column and its M01-M20 morphology series");
  options().read(s, *this);
}

void AssembleOptions::check() const { options().check(*this, "assemble"); }

namespace {

double blend_of(const AssembleOptions& o, int member) {
  return std::pow(static_cast<double>(member - 1) / (o.members - 1), o.blend_exponent);
}

std::string member_name(int k) {
  char name[16];
  std::snprintf(name, sizeof name, "M%02d", k);
  return name;
}

}  // namespace

Selection select_grains(const io::GrainTable& t, const AssembleOptions& o, const std::string& where) {
  if (t.size() == 0) throw SchemaError(cat(where, ": holds no grains"));
  Selection s;
  s.grains_in_file = t.size();
  auto complete = [&](size_t r) { return t.touches_edge.empty() || !t.touches_edge[r]; };
  auto edge_ok = [&](size_t r) { return !o.complete_grains_only || complete(r); };
  auto above_floor = [&](size_t r) {
    return edge_ok(r) && (t.voxel_count.empty() || t.voxel_count[r] >= static_cast<std::uint64_t>(o.min_voxels));
  };
  auto rows_where = [&](auto keep) {
    std::vector<size_t> rows;
    for (size_t r = 0; r < t.size(); ++r)
      if (keep(r)) rows.push_back(r);
    return rows;
  };
  const std::vector<size_t> floor_rows = rows_where(above_floor);
  const std::vector<size_t> edge_rows = rows_where(edge_ok);
  s.complete = rows_where(complete).size();
  s.above_floor = floor_rows.size();
  // d_ref: the median over the grains above the floor (or, when there are none, over the ones the
  // edge rule keeps, or over all).
  const std::vector<size_t> all_rows = rows_where([](size_t) { return true; });
  const std::vector<size_t>& median_rows = !floor_rows.empty() ? floor_rows : !edge_rows.empty() ? edge_rows : all_rows;
  std::vector<double> d;
  for (size_t r : median_rows) d.push_back(t.equivalent_diameter[r]);
  std::sort(d.begin(), d.end());
  s.reference_diameter = d.size() % 2 ? d[d.size() / 2] : 0.5 * (d[d.size() / 2 - 1] + d[d.size() / 2]);
  s.band_lo = o.band_min * s.reference_diameter;
  s.band_hi = o.band_max * s.reference_diameter;
  auto in_band = [&](size_t r) {
    return above_floor(r) && t.equivalent_diameter[r] >= s.band_lo && t.equivalent_diameter[r] <= s.band_hi;
  };
  const std::vector<size_t> band_rows = rows_where(in_band);
  s.in_band = band_rows.size();

  // The narrowest rule that leaves min_distinct grains.
  struct Step {
    const char* rule;
    std::vector<size_t> rows;
    const char* what;
  };
  const std::vector<Step> steps = {
      {"band", band_rows, "in the size band"},
      {"floor", floor_rows, o.complete_grains_only ? "complete grains above assemble.min_voxels" : "grains above assemble.min_voxels"},
      {"complete", edge_rows, o.complete_grains_only ? "complete grains (dust included)" : "grains (dust included)"},
      {"all", all_rows, "grains (cut ones and dust included)"},
  };
  size_t k = 0;
  while (k + 1 < steps.size() && static_cast<int>(steps[k].rows.size()) < o.min_distinct) ++k;
  if (k > 0)
    log::warn(where, ": only ", s.in_band, " grains in the size band [", o.band_min, ", ", o.band_max, "] x ",
              s.reference_diameter, " m (", s.above_floor, " above the floor, ", s.complete,
              " complete), fewer than assemble.min_distinct = ", o.min_distinct, "; using the ", steps[k].rows.size(), " ",
              steps[k].what, " (rule '", steps[k].rule, "')");
  s.rule = steps[k].rule;
  s.order = steps[k].rows;
  Rng rng(static_cast<std::uint64_t>(o.seed));
  for (size_t i = s.order.size(); i > 1; --i) std::swap(s.order[i - 1], s.order[rng.below(i)]);
  return s;
}

std::vector<size_t> column_rows(const std::vector<size_t>& order, size_t count) {
  if (order.empty()) return {};
  std::vector<size_t> pick(count);
  for (size_t i = 0; i < count; ++i) pick[i] = order[i % order.size()];
  return pick;
}

std::vector<io::Assembly> build_series(const std::string& grains_h5, const AssembleOptions& o,
                                       std::vector<SeriesSummary>* summary, ColumnReport* report) {
  o.check();
  const io::GrainTable table = io::read_grains(grains_h5);
  const Selection selection = select_grains(table, o, grains_h5);
  const size_t count = static_cast<size_t>(o.columns) * o.layers;
  // Members: the requested ones plus the first and last (they set the friction law).
  std::set<int> wanted(o.morphologies.begin(), o.morphologies.end());
  if (wanted.empty())
    for (int k = 1; k <= o.members; ++k) wanted.insert(k);
  std::set<int> needed = wanted;
  needed.insert(1);
  needed.insert(o.members);

  // The column and its shapes. A grain that fails is taken out of `usable` and everything is
  // recomputed from the rest (the scale depends on which grains the column holds).
  const std::string vdb = io::level_set_path(grains_h5);
  std::map<size_t, levelset::GrainShape> source;  // source row -> imaged shape, read as needed
  std::vector<size_t> usable = selection.order;
  std::vector<SkippedGrain> skipped;
  std::vector<size_t> pick, distinct;  // source rows: per grain of the column; in order of first use
  std::map<size_t, size_t> slot_of;    // source row -> shape index
  double scale = 0;
  std::vector<levelset::GrainShape> m01;
  std::map<int, std::vector<levelset::GrainShape>> shapes;
  for (;;) {
    if (usable.empty())
      throw NumericalError(cat(grains_h5, ": every eligible grain failed; the first, grain ", skipped.front().id, " (",
                               member_name(skipped.front().member), "): ", skipped.front().reason));
    pick = column_rows(usable, count);
    distinct.clear();
    slot_of.clear();
    for (size_t r : pick)
      if (!slot_of.count(r)) {
        slot_of[r] = distinct.size();
        distinct.push_back(r);
      }
    for (size_t r : distinct)
      if (!source.count(r)) {
        levelset::GrainShape g = levelset::shape_from_row(table, r);
        g.phi = levelset::to_grid(io::read_level_set(vdb, io::level_set_name(table.id[r])));
        source.emplace(r, std::move(g));
      }
    double dsum = 0;
    for (size_t r : pick) dsum += table.equivalent_diameter[r];
    scale = o.mean_diameter / (dsum / count);
    m01.assign(distinct.size(), {});
    for (size_t j = 0; j < distinct.size(); ++j) m01[j] = scale_shape(source.at(distinct[j]), scale);

    auto shape_options = [&](size_t j) {
      levelset::ShapeOptions so;
      so.smoothing = o.smoothing;
      so.node_spacing = o.node_spacing;
      // The same samples for every member of a grain: differences between members are then the
      // morph's, not sampling noise.
      so.seed = hash64(static_cast<std::uint64_t>(o.seed), table.id[distinct[j]]);
      return so;
    };
    // failure[j]: the first failure of shape j (members in ascending order, then the reference);
    // each task writes only its own j, and a grain that failed is not computed further.
    std::vector<std::string> failure(distinct.size());
    std::vector<int> failed_member(distinct.size(), 0);
    auto guarded = [&](size_t j, int k, auto&& f) {
      if (!failure[j].empty()) return;
      try {
        run_isolated(f);
      } catch (const NumericalError& e) {
        failure[j] = e.what();
        failed_member[j] = k;
      }
    };
    shapes.clear();
    Progress progress("morph", static_cast<std::int64_t>(needed.size() * distinct.size()), "shapes");
    for (int k : needed) {
      std::vector<levelset::GrainShape>& member = shapes[k];
      if (k == 1) {
        member = m01;
        for (auto& g : member) {  // in its own body frame
          g.centroid.setZero();
          g.orientation = Eigen::Quaterniond::Identity();
        }
        // The imaged grains keep their level sets, and their nodes unless grains.h5 placed them
        // for another spacing than assemble.node_spacing (edt_build.node_spacing differs).
        std::atomic<int> replaced{0};
        tbb::parallel_for(size_t(0), distinct.size(), [&](size_t j) {
          levelset::GrainShape& g = member[j];
          const double spacing = o.node_spacing * g.equivalent_diameter;
          if (levelset::node_count_for_spacing(g.morphology.surface_area, spacing) == g.nodes.position.size()) return;
          const levelset::ShapeOptions so = shape_options(j);
          guarded(j, 1, [&] { levelset::replace_nodes(g, spacing, so.seed, so.nodes); });
          ++replaced;
        });
        if (replaced > 0)
          log::info("assemble: M01: the nodes of ", replaced.load(), " of ", distinct.size(),
                    " grains placed again for assemble.node_spacing ", o.node_spacing, " (grains.h5 has them at another)");
        continue;
      }
      member.resize(distinct.size());
      const double t = blend_of(o, k);
      tbb::parallel_for(size_t(0), distinct.size(), [&](size_t j) {
        guarded(j, k, [&] { member[j] = morph_toward_sphere(m01[j], t, shape_options(j)); });
        progress.advance();
      });
    }
    // Roundness on each grain's own corners (levelset::tracked_roundness): the reference is the
    // grain re-measured through the members' pipeline (blend 0), so every member, M01 included,
    // is measured the same way, and a corner keeps counting (capped at 1) once it has rounded past
    // the inscribed radius, instead of dropping out of Wadell's mean.
    std::vector<levelset::GrainShape> reference(distinct.size());
    tbb::parallel_for(size_t(0), distinct.size(), [&](size_t j) {
      guarded(j, 1, [&] { reference[j] = morph_toward_sphere(m01[j], 0.0, shape_options(j)); });
      progress.advance();
    });
    progress.finish();
    auto in_grain_frame = [](const levelset::GrainShape& g) {  // body frame of the grain (M01)
      std::vector<Eigen::Vector3d> p(g.curvature.points.size());
      const Eigen::Matrix3d R = g.orientation.toRotationMatrix();
      for (size_t i = 0; i < p.size(); ++i) p[i] = g.centroid + R * g.curvature.points[i];
      return p;
    };
    std::vector<std::vector<Eigen::Vector3d>> reference_points(distinct.size());
    for (size_t j = 0; j < distinct.size(); ++j)
      if (failure[j].empty()) reference_points[j] = in_grain_frame(reference[j]);
    for (auto& [k, member] : shapes)
      tbb::parallel_for(size_t(0), distinct.size(), [&, k = k](size_t j) {
        guarded(j, k, [&] {
          const levelset::GrainShape& measured = k == 1 ? reference[j] : member[j];
          member[j].morphology.roundness_wadell =
              levelset::tracked_roundness(reference[j].curvature, reference_points[j], measured.curvature,
                                          k == 1 ? reference_points[j] : in_grain_frame(measured),
                                          measured.morphology.inscribed_radius);
        });
      });

    std::set<size_t> failed_rows;
    for (size_t j = 0; j < distinct.size(); ++j) {  // in the column's order
      if (failure[j].empty()) continue;
      const std::uint32_t id = table.id[distinct[j]];
      if (o.strict)
        throw NumericalError(cat(grains_h5, ": grain ", id, " (", member_name(failed_member[j]), "): ", failure[j],
                                 " (assemble.strict; without it the grain is dropped)"));
      log::warn(grains_h5, ": grain ", id, " dropped from the column (", member_name(failed_member[j]), "): ", failure[j]);
      skipped.push_back({id, failed_member[j], failure[j]});
      failed_rows.insert(distinct[j]);
    }
    if (failed_rows.empty()) break;
    usable.erase(std::remove_if(usable.begin(), usable.end(), [&](size_t r) { return failed_rows.count(r) > 0; }),
                 usable.end());
  }
  const size_t repeats = count - distinct.size();
  log::info("assemble: ", count, " grains from ", distinct.size(), " distinct (", repeats, " repeat, each with its own orientation)",
            ", rule '", selection.rule, "': ", selection.grains_in_file, " in the file, ", selection.complete, " complete, ",
            selection.above_floor, " above ", o.min_voxels, " voxels, ", selection.in_band, " in the band [", selection.band_lo,
            ", ", selection.band_hi, "] m (", o.band_min, "-", o.band_max, " x the median ", selection.reference_diameter,
            " m); scale ", scale, "; ", skipped.size(), " dropped");
  if (report) {
    report->selection = selection;
    report->distinct_used = distinct.size();
    report->repeats = repeats;
    report->scale = scale;
    report->skipped = skipped;
  }

  // Layout: each grain's box in the lab, over every member (principal axes along x, y, z).
  std::vector<Eigen::Quaterniond> turn(count);
  for (size_t i = 0; i < count; ++i) {
    Rng r(hash64(static_cast<std::uint64_t>(o.seed), 0x666c6970ull, i));
    const int flip = static_cast<int>(r.below(4));  // none, or 180° about x, y or z
    turn[i] = flip == 0 ? Eigen::Quaterniond::Identity()
                        : Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::Unit(flip - 1)));
  }
  // Box of grain i in member k, relative to its cell anchor (the M01 centre of mass).
  auto box_of = [&](size_t i, const levelset::GrainShape& g, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
    const Eigen::Matrix3d R = (turn[i] * g.orientation).toRotationMatrix();
    const Eigen::Vector3d c = turn[i] * g.centroid;
    lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    hi = -lo;
    for (const auto& p : g.nodes.position) {
      const Eigen::Vector3d q = c + R * p;
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    const double margin = 0.5 * g.phi.spacing();  // the solid may bulge between nodes
    lo.array() -= margin;
    hi.array() += margin;
  };
  std::vector<Eigen::Vector3d> box_lo(count, Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()));
  std::vector<Eigen::Vector3d> box_hi(count, -box_lo[0]);
  for (const auto& [k, member] : shapes)
    for (size_t i = 0; i < count; ++i) {
      Eigen::Vector3d lo, hi;
      box_of(i, member[slot_of[pick[i]]], lo, hi);
      box_lo[i] = box_lo[i].cwiseMin(lo);
      box_hi[i] = box_hi[i].cwiseMax(hi);
    }
  double gy = 0;
  for (size_t i = 0; i < count; ++i) gy = std::max(gy, box_hi[i].y() - box_lo[i].y());
  if (o.channel_gap > 0) {
    if (o.channel_gap * o.mean_diameter < gy)
      throw ConfigError(cat("assemble.channel_gap: ", o.channel_gap, " d is narrower than the widest grain across the "
                            "channel (", gy / o.mean_diameter, " d, in some member of the series); give at least that"));
    gy = o.channel_gap * o.mean_diameter;
  } else {
    gy *= 1 + o.clearance;
  }
  std::vector<Eigen::Vector3d> cell(count);
  double z = 0, width = 0;
  for (int row = 0; row < o.layers; ++row) {
    double height = 0;
    for (int col = 0; col < o.columns; ++col) {
      const size_t i = static_cast<size_t>(row) * o.columns + col;
      height = std::max(height, box_hi[i].z() - box_lo[i].z());
    }
    height *= 1 + o.clearance;
    double x = 0;
    for (int col = 0; col < o.columns; ++col) {
      const size_t i = static_cast<size_t>(row) * o.columns + col;
      const double w = (box_hi[i].x() - box_lo[i].x()) * (1 + o.clearance);
      // The anchor (M01 centre of mass) placed so that the box centre is the cell centre.
      const Eigen::Vector3d box_centre = 0.5 * (box_lo[i] + box_hi[i]);
      cell[i] = Eigen::Vector3d(x + 0.5 * w, 0.5 * gy, z + 0.5 * height) - box_centre;
      x += w;
    }
    width = std::max(width, x);
    z += height;
  }
  const double wx = width / o.columns;
  log::info("assemble: column ", o.columns, " x ", o.layers, ": ", width, " m wide (", width / o.mean_diameter,
            " d), ", z, " m tall (", z / o.mean_diameter, " d), side walls ", gy, " m apart");
  std::vector<io::AssemblyWall> walls = {
      {"floor", {0, 0, 0}, {0, 0, 1}, {0, 0, 0}, -1},
      {"back", {0, 0, 0}, {1, 0, 0}, {0, 0, 0}, -1},
      {"side_y0", {0, 0, 0}, {0, 1, 0}, {0, 0, 0}, -1},
      {"side_y1", {0, gy, 0}, {0, -1, 0}, {0, 0, 0}, -1},
      {"gate", {o.columns * wx, 0, 0}, {-1, 0, 0}, {0, 0, 0}, 0.0},
  };

  // Per-member means over the column's grains, and the friction law.
  auto mean_over_column = [&](int k, auto field) {
    double s = 0;
    for (size_t i = 0; i < count; ++i) s += field(shapes[k][slot_of[pick[i]]]);
    return s / count;
  };
  auto roundness = [](const levelset::GrainShape& g) { return g.morphology.roundness_wadell; };
  const double r_first = mean_over_column(1, roundness), r_last = mean_over_column(o.members, roundness);
  auto friction_of = [&](int k) {
    const double f = std::fabs(r_last - r_first) > 1e-12 ? (mean_over_column(k, roundness) - r_first) / (r_last - r_first)
                                                         : static_cast<double>(k - 1) / (o.members - 1);
    return o.friction_irregular + (o.friction_spheres - o.friction_irregular) * f;
  };

  std::vector<io::Assembly> out;
  for (int k : wanted) {
    const auto& member = shapes[k];
    io::Assembly a;
    a.morphology = k;
    a.blend = blend_of(o, k);
    a.source = grains_h5;
    for (size_t j = 0; j < member.size(); ++j) {
      levelset::append_row(a.shapes, member[j], table.id[distinct[j]]);
      io::DenseLevelSet d = levelset::to_dense(member[j].phi, static_cast<std::uint32_t>(j + 1));
      a.level_sets.push_back(std::move(d));
    }
    for (size_t i = 0; i < count; ++i) {
      const size_t j = slot_of[pick[i]];
      const auto& g = member[j];
      const Eigen::Quaterniond q = (turn[i] * g.orientation).normalized();
      const Eigen::Vector3d p = cell[i] + turn[i] * g.centroid;
      a.grain_shape.push_back(static_cast<std::int64_t>(j));
      a.position.push_back({p.x(), p.y(), p.z()});
      a.orientation.push_back({q.w(), q.x(), q.y(), q.z()});
      a.velocity.push_back({0, 0, 0});
      a.angular_velocity.push_back({0, 0, 0});
    }
    a.walls = walls;
    a.material.density = o.density;
    a.material.normal_stiffness = o.normal_stiffness;
    a.material.shear_stiffness = o.normal_stiffness / (2 * (1 + o.poisson_ratio));
    a.material.global_damping = o.global_damping;
    a.material.friction = friction_of(k);
    a.mean_sphericity = mean_over_column(k, [](const auto& g) { return g.morphology.sphericity_krumbein; });
    a.mean_sphericity_wadell = mean_over_column(k, [](const auto& g) { return g.morphology.sphericity_wadell; });
    a.mean_roundness = mean_over_column(k, roundness);
    if (summary) {
      SeriesSummary s;
      s.member = k;
      s.blend = a.blend;
      s.mean_sphericity = a.mean_sphericity;
      s.mean_sphericity_wadell = a.mean_sphericity_wadell;
      s.mean_roundness = a.mean_roundness;
      s.friction = a.material.friction;
      for (size_t j = 0; j < member.size(); ++j)
        s.max_mass_error = std::max(s.max_mass_error, std::fabs(member[j].volume - m01[j].volume) / m01[j].volume);
      summary->push_back(s);
    }
    out.push_back(std::move(a));
  }
  return out;
}

namespace {
// A CSV field that may hold commas or quotes.
std::string quoted(const std::string& text) {
  std::string q = "\"";
  for (char c : text) {
    if (c == '"') q += '"';
    q += c == '\n' ? ' ' : c;
  }
  return q + "\"";
}
}  // namespace

std::string series_csv(const std::vector<SeriesSummary>& summary, const ColumnReport& report) {
  const Selection& sel = report.selection;
  std::string ids;  // ';'-separated, so that the field needs no quotes
  for (const auto& k : report.skipped) ids += (ids.empty() ? "" : ";") + std::to_string(k.id);
  std::ostringstream csv;
  csv << "member,blend,mean_sphericity_krumbein,mean_sphericity_wadell,mean_roundness,friction,max_mass_error,"
         "grains_in_file,complete,above_floor,in_band,rule,band_min_m,band_max_m,reference_diameter_m,distinct_used,"
         "repeats,scale,skipped,skipped_ids\n";
  for (const auto& s : summary) {
    csv << s.member << "," << s.blend << "," << s.mean_sphericity << "," << s.mean_sphericity_wadell << ","
        << s.mean_roundness << "," << s.friction << "," << s.max_mass_error << "," << sel.grains_in_file << ","
        << sel.complete << "," << sel.above_floor << "," << sel.in_band << "," << sel.rule << "," << sel.band_lo << ","
        << sel.band_hi << "," << sel.reference_diameter << "," << report.distinct_used << "," << report.repeats << ","
        << report.scale << "," << report.skipped.size() << "," << ids << "\n";
  }
  return csv.str();
}

void run_assemble(const AssembleOptions& options, io::Context& ctx) {
  const std::string in = ctx.inputs()[0];
  std::vector<SeriesSummary> summary;
  ColumnReport report;
  std::vector<io::Assembly> series = build_series(in, options, &summary, &report);
  const fs::path dir = ctx.output();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(cat("cannot create the folder '", dir.string(), "': ", ec.message()));
  h5::FileInfo info = ctx.file_info("", "");
  for (const auto& a : series) {
    io::write_assembly((dir / (member_name(a.morphology) + ".h5")).string(), a, info);
  }
  io::write_text_file(dir / "series.csv", series_csv(summary, report));
  std::ostringstream skipped;
  skipped << "id,member,reason\n";
  for (const auto& k : report.skipped) skipped << k.id << "," << k.member << "," << quoted(k.reason) << "\n";
  io::write_text_file(dir / "skipped.csv", skipped.str());
  const auto& first = summary.front();
  log::info("wrote ", series.size(), " members to ", dir.string(), " (", options.columns * options.layers,
            " grains each); M", first.member, ": sphericity ", first.mean_sphericity, ", roundness ", first.mean_roundness,
            "; see series.csv", report.skipped.empty() ? "" : cat(" and skipped.csv (", report.skipped.size(), " grains dropped)"));
}

}  // namespace idem::assembly
