// The column's grain selection on scans with a wide size distribution (column.hpp): complete
// grains only, a size band around the median of the grains above the dust floor, a seeded order,
// a stated fallback, and a grain that fails dropped (or, strict, an error naming it), the same on
// any thread count.
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "idem/assembly/column.hpp"
#include "idem/core/error.hpp"
#include "idem/core/random.hpp"
#include "idem/io/grains_file.hpp"
#include "idem/io/labels_file.hpp"
#include "idem/levelset/edt_build.hpp"

using namespace idem;
namespace fs = std::filesystem;

namespace {
constexpr double kVoxel = 40e-6;  // m, as the shipped sample

// A table with only what the selection reads: id, equivalent diameter, voxel count, edge flag.
struct Row {
  double d;  // m
  std::uint64_t voxels;
  bool edge;
};
io::GrainTable table_of(const std::vector<Row>& rows) {
  io::GrainTable t;
  for (size_t r = 0; r < rows.size(); ++r) {
    t.id.push_back(static_cast<std::uint32_t>(r + 1));
    t.equivalent_diameter.push_back(rows[r].d);
    t.voxel_count.push_back(rows[r].voxels);
    t.touches_edge.push_back(rows[r].edge ? 1 : 0);
  }
  return t;
}

// Rows 0-11: sand, 0.9-1.1 mm; 12-14: giants, 3 mm; 15-16: sand cut by the edge; 17-46: dust,
// 0.1 mm and 20 voxels (more dust than sand: without the floor the median would be dust).
io::GrainTable wide_table() {
  std::vector<Row> rows;
  for (int i = 0; i < 12; ++i) rows.push_back({(0.9 + 0.2 * i / 11.0) * 1e-3, 12000, false});
  for (int i = 0; i < 3; ++i) rows.push_back({3e-3, 400000, false});
  for (int i = 0; i < 2; ++i) rows.push_back({1e-3, 6000, true});
  for (int i = 0; i < 30; ++i) rows.push_back({0.1e-3, 20, false});
  return table_of(rows);
}

assembly::AssembleOptions few_distinct() {
  assembly::AssembleOptions o;
  o.min_distinct = 5;
  return o;
}
}  // namespace

TEST(SelectGrains, TakesTheCompleteGrainsInTheBandAroundTheMedianAboveTheDustFloor) {
  const io::GrainTable t = wide_table();
  const assembly::Selection s = assembly::select_grains(t, few_distinct());
  EXPECT_EQ(s.rule, "band");
  EXPECT_EQ(s.grains_in_file, 47u);
  EXPECT_EQ(s.complete, 45u);
  EXPECT_EQ(s.above_floor, 15u);  // 12 sand + 3 giants
  EXPECT_EQ(s.in_band, 12u);
  // The median of the 15 complete grains above the floor: the 8th, sand row 7.
  EXPECT_DOUBLE_EQ(s.reference_diameter, t.equivalent_diameter[7]);
  EXPECT_DOUBLE_EQ(s.band_lo, 0.67 * s.reference_diameter);
  EXPECT_DOUBLE_EQ(s.band_hi, 1.5 * s.reference_diameter);
  std::vector<size_t> sorted = s.order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<size_t> sand(12);
  for (size_t r = 0; r < 12; ++r) sand[r] = r;
  EXPECT_EQ(sorted, sand);  // every sand grain once; no giant, no cut grain, no dust
}

TEST(SelectGrains, TheOrderIsTheSeedsAndOnlyTheSeeds) {
  const io::GrainTable t = wide_table();
  auto o = few_distinct();
  const auto a = assembly::select_grains(t, o);
  const auto b = assembly::select_grains(t, o);
  EXPECT_EQ(a.order, b.order);
  o.seed = 2;
  const auto c = assembly::select_grains(t, o);
  EXPECT_NE(a.order, c.order);
  std::vector<size_t> sa = a.order, sc = c.order;
  std::sort(sa.begin(), sa.end());
  std::sort(sc.begin(), sc.end());
  EXPECT_EQ(sa, sc);  // the same grains, another order
  // The column takes them in that order, reused from the start when it needs more.
  const auto rows = assembly::column_rows(a.order, 30);
  for (size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(rows[i], a.order[i % a.order.size()]);
}

TEST(SelectGrains, TooFewInTheBandWidensTheRuleOneStepAtATime) {
  const io::GrainTable t = wide_table();
  auto o = few_distinct();
  o.min_distinct = 13;  // 12 in the band, 15 above the floor
  auto s = assembly::select_grains(t, o);
  EXPECT_EQ(s.rule, "floor");
  EXPECT_EQ(s.order.size(), 15u);
  o.min_distinct = 16;  // 45 complete
  s = assembly::select_grains(t, o);
  EXPECT_EQ(s.rule, "complete");
  EXPECT_EQ(s.order.size(), 45u);
  o.min_distinct = 46;  // 47 in all, and nothing left to widen beyond
  s = assembly::select_grains(t, o);
  EXPECT_EQ(s.rule, "all");
  EXPECT_EQ(s.order.size(), 47u);
  o.min_distinct = 1000;
  EXPECT_EQ(assembly::select_grains(t, o).rule, "all");
  EXPECT_THROW(assembly::select_grains(io::GrainTable{}, o), SchemaError);
}

TEST(SelectGrains, ANarrowSampleKeepsEveryCompleteGrain) {
  // The shipped sample's spread (sd of ln d 0.10): 3 sd either side of the median is inside the
  // default band, so the selection is that of every complete grain, in the same order as before.
  std::vector<Row> rows;
  for (int i = 0; i < 101; ++i) {
    const double z = -3.0 + 6.0 * i / 100;  // -3 sd ... +3 sd
    const double d = 0.88e-3 * std::exp(0.10 * z);
    rows.push_back({d, static_cast<std::uint64_t>(M_PI / 6 * std::pow(d / kVoxel, 3)), i % 7 == 0});
  }
  const io::GrainTable t = table_of(rows);
  const auto s = assembly::select_grains(t, assembly::AssembleOptions{});
  EXPECT_EQ(s.rule, "band");
  EXPECT_EQ(s.in_band, s.complete);
  std::vector<size_t> complete;  // the rule before the band: every complete grain, shuffled
  for (size_t r = 0; r < t.size(); ++r)
    if (!t.touches_edge[r]) complete.push_back(r);
  Rng rng(1);
  for (size_t i = complete.size(); i > 1; --i) std::swap(complete[i - 1], complete[rng.below(i)]);
  EXPECT_EQ(s.order, complete);
}

namespace {
// A scan with grains from dust to giants (voxels of 40 µm, 96³): 12 sand grains (spheres of
// radius 7 voxels and ellipsoids 9 × 7 × 5.5, d about 14 voxels), 3 giants (radius 12, 1.7 × d),
// 2 small grains (radius 4, 0.57 × d, about 260 voxels), 2 sand grains cut by the scan's edge and
// 16 dust grains (radius 2.5, about 65 voxels), one per cell of 24 voxels.
struct WideGrains {
  std::string path;
  std::set<std::uint32_t> sand, giants, small, cut, dust;
  WideGrains() {
    const fs::path dir = fs::path(IDEM_BINARY_DIR) / "test-work" / "unit_assembly_selection";
    fs::create_directories(dir);
    const std::string stem = (dir / ("wide-" + std::to_string(::getpid()))).string();
    path = stem + "-grains.h5";
    io::LabelVolume v;
    const size_t n = 96;
    v.labels = Array3<std::uint32_t>(n, n, n, 0);
    struct Blob {
      Eigen::Vector3d centre, semi;  // voxels
      std::set<std::uint32_t>* kind;
    };
    std::vector<Blob> blobs;
    auto cell = [](int i, int j, int k) { return Eigen::Vector3d(12 + 24 * i, 12 + 24 * j, 12 + 24 * k); };
    int next = 0;
    std::vector<Eigen::Vector3i> cells;
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) cells.emplace_back(i, j, k);
    // Giants in interior cells, far enough from the border.
    for (const Eigen::Vector3i& c : {Eigen::Vector3i(1, 1, 1), Eigen::Vector3i(2, 2, 1), Eigen::Vector3i(1, 2, 2)})
      blobs.push_back({cell(c.x(), c.y(), c.z()), Eigen::Vector3d::Constant(12), &giants});
    std::set<std::tuple<int, int, int>> used = {{1, 1, 1}, {2, 2, 1}, {1, 2, 2}};
    auto take = [&]() {
      while (used.count({cells[next].x(), cells[next].y(), cells[next].z()})) ++next;
      const Eigen::Vector3i c = cells[next++];
      return cell(c.x(), c.y(), c.z());
    };
    for (int i = 0; i < 12; ++i)
      blobs.push_back({take(), i % 3 == 2 ? Eigen::Vector3d(9, 7, 5.5) : Eigen::Vector3d::Constant(7), &sand});
    for (int i = 0; i < 2; ++i) blobs.push_back({take(), Eigen::Vector3d::Constant(4), &small});
    for (int i = 0; i < 16; ++i) blobs.push_back({take(), Eigen::Vector3d::Constant(2.5), &dust});
    for (const double y : {12.0, 60.0})  // across the x = 0 face, in the top layer (left empty)
      blobs.push_back({Eigen::Vector3d(4, y, 84), Eigen::Vector3d::Constant(7), &cut});
    for (size_t b = 0; b < blobs.size(); ++b) {
      const std::uint32_t id = static_cast<std::uint32_t>(b + 1);
      blobs[b].kind->insert(id);
      const Eigen::Vector3d& c = blobs[b].centre;
      const Eigen::Vector3d& e = blobs[b].semi;
      for (size_t z = 0; z < n; ++z)
        for (size_t y = 0; y < n; ++y)
          for (size_t x = 0; x < n; ++x)
            if ((Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5) - c).cwiseQuotient(e).norm() < 1) v.labels(z, y, x) = id;
    }
    v.voxel_size = kVoxel;
    v.voxel_size_zyx = {kVoxel, kVoxel, kVoxel};
    io::count_labels(v);
    h5::FileInfo info;
    info.creator = "test_assembly";
    io::write_labels(stem + "-labels.h5", v, info);
    levelset::edt_build(levelset::EdtBuildOptions{}, stem + "-labels.h5", path, info);
    std::error_code ec;
    fs::remove(stem + "-labels.h5", ec);
  }
  ~WideGrains() {
    std::error_code ec;
    fs::remove(path, ec);
    fs::remove(fs::path(path).replace_extension(".vdb"), ec);
  }
};
const WideGrains& wide_grains() {
  static const WideGrains grains;
  return grains;
}

// A 3 x 2 column, M01 and the sphere (M02) only: a few seconds.
assembly::AssembleOptions short_series() {
  assembly::AssembleOptions o;
  o.columns = 3;
  o.layers = 2;
  o.members = 2;
  o.min_voxels = 150;  // the dust (about 65 voxels) below, the small grains (about 260) above
  o.min_distinct = 4;
  return o;
}

std::vector<std::uint32_t> column_ids(const io::Assembly& a) {
  std::vector<std::uint32_t> ids;
  for (std::int64_t s : a.grain_shape) ids.push_back(a.shapes.id[static_cast<size_t>(s)]);
  return ids;
}
}  // namespace

TEST(WideScan, TheColumnHoldsOnlyCompleteGrainsOfTheBand) {
  const WideGrains& w = wide_grains();
  const io::GrainTable t = io::read_grains(w.path);
  ASSERT_EQ(t.size(), 35u);  // no grain skipped by edt-build
  std::vector<assembly::SeriesSummary> summary;
  assembly::ColumnReport report;
  const auto series = assembly::build_series(w.path, short_series(), &summary, &report);
  ASSERT_EQ(series.size(), 2u);
  const auto& s = report.selection;
  EXPECT_EQ(s.rule, "band");
  EXPECT_EQ(s.grains_in_file, 35u);
  EXPECT_EQ(s.complete, 33u);
  EXPECT_EQ(s.above_floor, 17u);  // sand, giants and the small ones
  EXPECT_EQ(s.in_band, 12u);      // the sand
  EXPECT_GT(s.reference_diameter, 12.5 * kVoxel);  // a sand grain's, not dust's
  EXPECT_LT(s.reference_diameter, 16 * kVoxel);
  EXPECT_EQ(report.distinct_used, 6u);
  EXPECT_EQ(report.repeats, 0u);
  EXPECT_TRUE(report.skipped.empty());
  for (const auto& a : series) {
    const auto ids = column_ids(a);
    ASSERT_EQ(ids.size(), 6u);
    for (std::uint32_t id : ids) EXPECT_TRUE(w.sand.count(id)) << "grain " << id << " is not one of the sand grains";
  }
  // series.csv: the columns of before, then the selection's.
  const std::string csv = assembly::series_csv(summary, report);
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header,
            "member,blend,mean_sphericity_krumbein,mean_sphericity_wadell,mean_roundness,friction,max_mass_error,"
            "grains_in_file,complete,above_floor,in_band,rule,band_min_m,band_max_m,reference_diameter_m,distinct_used,"
            "repeats,scale,skipped,skipped_ids");
  const std::string first = csv.substr(header.size() + 1, csv.find('\n', header.size() + 1) - header.size() - 1);
  EXPECT_NE(first.find(",35,33,17,12,band,"), std::string::npos) << first;
  EXPECT_NE(first.find(",6,0,"), std::string::npos) << first;  // distinct_used, repeats
  EXPECT_EQ(first.substr(first.size() - 3), ",0,") << first;      // none skipped
}

TEST(WideScan, AnotherSeedAnotherColumnTheSameSeedTheSame) {
  const WideGrains& w = wide_grains();
  auto o = short_series();
  o.morphologies = {1};
  const auto a = assembly::build_series(w.path, o);
  const auto b = assembly::build_series(w.path, o);
  o.seed = 2;
  const auto c = assembly::build_series(w.path, o);
  EXPECT_EQ(column_ids(a[0]), column_ids(b[0]));
  EXPECT_EQ(a[0].position, b[0].position);
  EXPECT_NE(column_ids(a[0]), column_ids(c[0]));
  for (std::uint32_t id : column_ids(c[0])) EXPECT_TRUE(w.sand.count(id)) << id;
}

TEST(WideScan, AGrainThatFailsIsDroppedAndReplacedOrWithStrictNamed) {
  // A copy of the wide scan in which the first grain of the column claims a volume its level set
  // cannot keep (a millionth of its own): its sphere (M02) is empty, so its morph fails.
  const WideGrains& w = wide_grains();
  const std::string bad = fs::path(w.path).replace_filename("bad-" + std::to_string(::getpid()) + "-grains.h5").string();
  h5::FileInfo info;
  io::GrainTable t = io::read_grains(w.path, &info);
  const auto o = short_series();
  const assembly::Selection s = assembly::select_grains(t, o);
  const size_t victim = s.order[0];
  t.volume[victim] *= 1e-6;
  io::write_grains(bad, t, info);
  fs::copy_file(io::level_set_path(w.path), io::level_set_path(bad), fs::copy_options::overwrite_existing);

  assembly::ColumnReport report;
  const auto series = assembly::build_series(bad, o, nullptr, &report);
  ASSERT_EQ(report.skipped.size(), 1u);
  EXPECT_EQ(report.skipped[0].id, t.id[victim]);
  EXPECT_FALSE(report.skipped[0].reason.empty());
  for (const auto& a : series) {
    const auto ids = column_ids(a);
    ASSERT_EQ(ids.size(), 6u);  // still full: the next grain in the order took its place
    EXPECT_EQ(std::count(ids.begin(), ids.end(), t.id[victim]), 0);
    EXPECT_EQ(ids[5], t.id[s.order[6]]);
  }
  // The same on one thread.
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    assembly::ColumnReport serial;
    const auto again = assembly::build_series(bad, o, nullptr, &serial);
    ASSERT_EQ(serial.skipped.size(), 1u);
    EXPECT_EQ(serial.skipped[0].id, report.skipped[0].id);
    EXPECT_EQ(serial.skipped[0].reason, report.skipped[0].reason);
    EXPECT_EQ(again[1].position, series[1].position);
  }
  auto strict = o;
  strict.strict = true;
  try {
    assembly::build_series(bad, strict);
    ADD_FAILURE() << "strict: no error";
  } catch (const NumericalError& e) {
    EXPECT_EQ(e.code(), ExitCode::kNumerical);
    EXPECT_NE(std::string(e.what()).find("grain " + std::to_string(t.id[victim])), std::string::npos) << e.what();
  }
  std::error_code ec;
  fs::remove(bad, ec);
  fs::remove(io::level_set_path(bad), ec);
}
