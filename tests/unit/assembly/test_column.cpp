// The collapse column and its morphology series, on grains built from the shipped sample's truth.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>

#include "idem/assembly/column.hpp"
#include "idem/core/error.hpp"
#include "idem/core/random.hpp"
#include "idem/dem/engine.hpp"
#include "idem/dem/scene.hpp"
#include "idem/io/grains_file.hpp"
#include "idem/levelset/edt_build.hpp"

using namespace idem;
namespace fs = std::filesystem;

namespace {
// grains.h5 from data_samples/sand_ct/truth.h5, built once per test process with the code under
// test (a file kept between builds would test the grains of an older build), under a name of its
// own so that tests running in parallel do not share it, and removed when the process ends.
struct SampleGrains {
  std::string path;
  SampleGrains() {
    const fs::path dir = fs::path(IDEM_BINARY_DIR) / "test-work" / "unit_assembly";
    fs::create_directories(dir);
    path = (dir / ("grains-" + std::to_string(::getpid()) + ".h5")).string();
    levelset::edt_build(levelset::EdtBuildOptions{}, std::string(IDEM_SOURCE_DIR) + "/data_samples/sand_ct/truth.h5",
                        path, {});
  }
  ~SampleGrains() {
    std::error_code ec;
    fs::remove(path, ec);
    fs::remove(fs::path(path).replace_extension(".vdb"), ec);
  }
};
const std::string& sample_grains() {
  static const SampleGrains grains;
  return grains.path;
}

assembly::AssembleOptions small_column() {
  assembly::AssembleOptions o;
  o.columns = 3;
  o.layers = 4;
  return o;
}
}  // namespace

TEST(Series, EveryMemberKeepsEveryGrainsMassAndShapeMetricsRiseToTheSphere) {
  std::vector<assembly::SeriesSummary> summary;
  const auto series = assembly::build_series(sample_grains(), small_column(), &summary);
  ASSERT_EQ(series.size(), 20u);
  ASSERT_EQ(summary.size(), 20u);
  for (const auto& s : summary) {
    // Every grain keeps its mass across M1-M20, relative error below 5e-5.
    EXPECT_LT(s.max_mass_error, 5e-5) << "member " << s.member;
  }
  for (size_t k = 1; k < summary.size(); ++k) {
    // Monotone: each member is a stronger blend towards the sphere.
    EXPECT_GT(summary[k].mean_sphericity, summary[k - 1].mean_sphericity) << "member " << summary[k].member;
  }
  // Roundness over every fourth member (M01, M05, M09, M13, M17, M20): on these 12 grains the
  // measurement's scatter (about 0.2 % of the mean, a dip of that size was seen at M03 → M04) is
  // a third of the rise per member (about 0.6 %), while four members rise by 2 % or more. Every
  // member of the 288-grain series must rise: test_assembly_slow.
  for (size_t k : {4u, 8u, 12u, 16u, 19u}) {
    const size_t prev = k == 19u ? 16u : k - 4;
    EXPECT_GT(summary[k].mean_roundness, summary[prev].mean_roundness) << "member " << summary[k].member;
  }
  EXPECT_GE(summary.back().mean_sphericity, 0.99);  // M20: spheres
  // Friction: 0.5 at M01, 0.25 at M20, linear in roundness between.
  EXPECT_DOUBLE_EQ(summary.front().friction, 0.5);
  EXPECT_DOUBLE_EQ(summary.back().friction, 0.25);
  const auto& a = summary.front();
  const auto& b = summary.back();
  for (const auto& s : summary) {
    const double expected = 0.5 + (0.25 - 0.5) * (s.mean_roundness - a.mean_roundness) / (b.mean_roundness - a.mean_roundness);
    EXPECT_NEAR(s.friction, expected, 1e-12);
  }
  // Grain i is the same grain in every member: same shape row, same place (within the small
  // shift of its centre of mass as it morphs, below a tenth of a diameter).
  for (size_t i = 0; i < series[0].grain_shape.size(); ++i) {
    EXPECT_EQ(series[0].grain_shape[i], series[19].grain_shape[i]);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(series[0].position[i][c], series[19].position[i][c], 0.1 * 0.85e-3);
  }
}

TEST(Series, TheColumnStartsWithoutContactsInsideItsWallsAndBehindTheGate) {
  auto o = small_column();
  o.morphologies = {1, 20};
  const auto series = assembly::build_series(sample_grains(), o);
  for (const auto& a : series) {
    dem::System sys = dem::system_from_assembly(a, Eigen::Vector3d(0, 0, -9.81));
    for (auto& w : sys.walls) w.release_time = -1;  // the gate too, as at t = 0
    dem::Engine engine(sys);
    engine.compute_forces(1e-7);
    EXPECT_EQ(engine.stats().contact_nodes, 0) << "M" << a.morphology << " starts with grains touching";
    ASSERT_EQ(a.walls.size(), 5u);
    EXPECT_EQ(a.walls[4].release_time, 0.0);  // the gate opens at t = 0
    EXPECT_EQ(a.grain_shape.size(), 12u);
    EXPECT_EQ(a.morphology == 1 ? 0.0 : 1.0, a.blend);
  }
}

// assemble.channel_gap sets the side walls' gap in mean diameters, the grains centred between
// them; narrower than the widest grain across, it is refused. assemble.node_spacing acts on
// every member, M01 (whose level sets come from grains.h5) included: halving the spacing
// gives about 4 times the nodes (N = A / (√3/2 s²), rounded per grain: 3.5-4.5 allows that).
TEST(Series, TheChannelGapAndTheNodeSpacingActOnEveryMember) {
  auto o = small_column();
  o.morphologies = {1, 20};
  const auto base = assembly::build_series(sample_grains(), o);
  auto wide = o;
  wide.channel_gap = 2.0;
  wide.node_spacing = 0.05;
  const auto series = assembly::build_series(sample_grains(), wide);
  ASSERT_EQ(series.size(), base.size());
  for (std::size_t m = 0; m < series.size(); ++m) {
    const auto& a = series[m];
    EXPECT_NEAR(a.walls[3].point[1], 2.0 * wide.mean_diameter, 1e-15);  // side_y1
    for (const auto& p : a.position) EXPECT_NEAR(p[1], wide.mean_diameter, 0.3 * wide.mean_diameter);
    std::size_t n_base = base[m].shapes.node_position.size(), n_fine = a.shapes.node_position.size();
    EXPECT_GT(static_cast<double>(n_fine) / n_base, 3.5) << "M" << a.morphology;
    EXPECT_LT(static_cast<double>(n_fine) / n_base, 4.5) << "M" << a.morphology;
  }
  auto narrow = o;
  narrow.channel_gap = 0.5;
  try {
    assembly::build_series(sample_grains(), narrow);
    ADD_FAILURE() << "a channel narrower than its grains was built";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("narrower than the widest grain"), std::string::npos) << e.what();
  }
}

TEST(Series, TheDefaultSizeBandKeepsTheSamplesSelection) {
  // The sample is narrow (sd of ln d 0.11): the default band and floor keep every complete grain,
  // and the order is the one of the rule before them (every complete grain, shuffled with
  // Rng(seed)), so the sample's columns are unchanged.
  const io::GrainTable t = io::read_grains(sample_grains());
  const assembly::Selection s = assembly::select_grains(t, assembly::AssembleOptions{});
  EXPECT_EQ(s.rule, "band");
  EXPECT_GE(s.complete, 80u);
  EXPECT_EQ(s.above_floor, s.complete);
  EXPECT_EQ(s.in_band, s.complete);
  std::vector<size_t> before;
  for (size_t r = 0; r < t.size(); ++r)
    if (!t.touches_edge[r]) before.push_back(r);
  Rng rng(1);
  for (size_t i = before.size(); i > 1; --i) std::swap(before[i - 1], before[rng.below(i)]);
  EXPECT_EQ(s.order, before);
}
