// What real scans ask of the level-set pipeline: any voxel size gives the same grain in voxel
// units (OpenVDB included), large grains are resampled to a bounded resolution at a stated cost
// in accuracy, and a grain that cannot be built is skipped and recorded, never the whole run.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"
#include "idem/io/grains_file.hpp"
#include "idem/io/labels_file.hpp"
#include "idem/io/vdb.hpp"
#include "idem/levelset/edt_build.hpp"
#include "idem/levelset/grain_io.hpp"
#include "idem/levelset/grain_shape.hpp"
#include "idem/levelset/size_distribution.hpp"

using namespace idem;
using namespace idem::levelset;
namespace fs = std::filesystem;

namespace {
constexpr double kPi = 3.14159265358979323846;

fs::path work(const std::string& name) {
  const fs::path p = fs::path(IDEM_BINARY_DIR) / "test-work" / "levelset_real_grains" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

h5::FileInfo info() {
  h5::FileInfo i;
  i.creator = "test_levelset";
  i.config = "edt_build: {}";
  return i;
}

// An irregular grain: a turned ellipsoid with a bump and a flat cut, `n` voxels across.
Array3<std::uint8_t> irregular_mask(int n) {
  Array3<std::uint8_t> m(n, n, n, 0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const double c = 0.5 * n;
  const Eigen::Vector3d semi(0.42 * n, 0.3 * n, 0.24 * n), bump(0.25 * n, 0.15 * n, 0.1 * n);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const Eigen::Vector3d p(x + 0.5 - c, y + 0.5 - c, z + 0.5 - c);
        const bool ell = (R.transpose() * p).cwiseQuotient(semi).norm() < 1;
        const bool knob = (p - bump).norm() < 0.16 * n;
        m(z, y, x) = (ell || knob) && p.z() < 0.2 * n;
      }
  return m;
}

}  // namespace

// Units: the same mask at 0.1 µm, 1 µm and 1 mm voxels. Every grid algorithm runs in voxels and
// the scale is applied once, so volumes scale as h³ and inertias as h⁵ to rounding (1e-9
// relative: one multiplication by h, in double), and the dimensionless measures are identical.
TEST(RealGrains, AnyVoxelSizeGivesTheSameGrainInVoxelUnits) {
  const Array3<std::uint8_t> m = irregular_mask(28);
  ShapeOptions o;
  o.seed = 3;
  const double sizes[3] = {1e-7, 1e-6, 1e-3};
  GrainShape g[3];
  for (int i = 0; i < 3; ++i) ASSERT_NO_THROW(g[i] = build_shape(m, {sizes[i], sizes[i], sizes[i]}, o)) << sizes[i];
  for (int i = 1; i < 3; ++i) {
    const double f = sizes[i] / sizes[0];
    EXPECT_NEAR(g[i].volume / (g[0].volume * f * f * f), 1.0, 1e-9);
    EXPECT_NEAR(g[i].principal_inertia.x() / (g[0].principal_inertia.x() * std::pow(f, 5)), 1.0, 1e-9);
    EXPECT_NEAR(g[i].equivalent_diameter / (g[0].equivalent_diameter * f), 1.0, 1e-9);
    EXPECT_EQ(g[i].morphology.sphericity_krumbein, g[0].morphology.sphericity_krumbein);
    EXPECT_EQ(g[i].morphology.sphericity_wadell, g[0].morphology.sphericity_wadell);
    EXPECT_EQ(g[i].morphology.roundness_wadell, g[0].morphology.roundness_wadell);
    ASSERT_EQ(g[i].nodes.position.size(), g[0].nodes.position.size());
    EXPECT_NEAR((g[i].nodes.position[5] - g[0].nodes.position[5] * f).norm(), 0, 1e-9 * g[i].equivalent_diameter);
  }
  // The level set in grains.vdb at 0.1 µm and 1 mm: OpenVDB in voxel units, read back in metres.
  const fs::path dir = work("vdb_units");
  for (int i : {0, 2}) {
    const std::string path = (dir / cat("g", i, ".vdb")).string();
    ASSERT_NO_THROW(io::write_level_sets(path, {to_dense(g[i].phi, 7)}, 3.0)) << sizes[i];
    const io::DenseLevelSet back = io::read_level_set(path, "grain_7");
    EXPECT_NEAR(back.spacing / g[i].phi.spacing(), 1.0, 1e-15);
    EXPECT_NEAR(back.origin[0], g[i].phi.origin().x(), 1e-12 * sizes[i]);
    EXPECT_NEAR(back.band / (3.0 * g[i].phi.spacing()), 1.0, 1e-6);
    ASSERT_EQ(back.values.size(), g[i].phi.values().size());
    // Inside the band the values are the grid's to float precision (two roundings).
    double worst = 0;
    for (size_t k = 0; k < back.values.size(); ++k)
      if (std::abs(g[i].phi.values()[k]) < 2.5 * g[i].phi.spacing())
        worst = std::max(worst, std::abs(back.values[k] - g[i].phi.values()[k]) / g[i].phi.spacing());
    EXPECT_LT(worst, 1e-6) << sizes[i];
  }
}

// Resolution control: a sphere 120 voxels across built at most 40 voxels across. The level set's
// spacing is 3 scan voxels; the volume is the fine mask's (volume preservation), and the shape
// measures are those of a sphere at 40 voxels per diameter: Wadell sphericity within 2 % of 1
// and roundness within 5 % of 1 (the faceting of a 40-voxel raster), inertia within 0.5 %.
TEST(RealGrains, LargeGrainsAreResampledToTheTargetResolution) {
  const int n = 124;
  const double r = 60, h = 10e-6;
  Array3<std::uint8_t> m(n, n, n, 0);
  std::uint64_t count = 0;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const bool in = Eigen::Vector3d(x + 0.5 - 62, y + 0.5 - 62, z + 0.5 - 62).norm() < r;
        m(z, y, x) = in;
        count += in;
      }
  ShapeOptions o;
  o.max_voxels_per_diameter = 40;
  const GrainShape g = build_shape(m, {h, h, h}, o);
  EXPECT_NEAR(g.mask_voxels_per_diameter, 120, 0.2);
  EXPECT_NEAR(g.resample_factor, g.mask_voxels_per_diameter / 40, 1e-12);
  EXPECT_NEAR(g.phi.spacing() / (g.resample_factor * h), 1.0, 1e-12);
  const double V = static_cast<double>(count) * h * h * h;
  EXPECT_NEAR(g.volume / V, 1.0, 2e-3);
  const double R = r * h, I = 8.0 / 15.0 * kPi * std::pow(R, 5);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(g.principal_inertia[a] / I, 1.0, 5e-3);
  EXPECT_NEAR(g.morphology.sphericity_wadell, 1.0, 0.02);
  EXPECT_NEAR(g.morphology.roundness_wadell, 1.0, 0.05);
  // Off: built at the scan's resolution.
  o.max_voxels_per_diameter = 0;
  Array3<std::uint8_t> small = irregular_mask(20);
  EXPECT_EQ(build_shape(small, {h, h, h}, o).resample_factor, 1.0);
}

// One grain never kills a run: a label volume with a sphere, a one-voxel-thin plate (its
// smoothed field has no zero level: the shell fragment that stopped a user's run), a speck below
// min_voxels and a grain cut by the border. The run succeeds; /skipped lists the plate and the
// speck with their reasons; strict makes the plate an error naming it; border: drop skips the
// cut grain too.
TEST(RealGrains, AGrainThatCannotBeBuiltIsSkippedAndRecorded) {
  const fs::path dir = work("skip");
  const double h = 5e-6;
  io::LabelVolume v;
  v.labels = Array3<std::uint32_t>(40, 40, 60, 0);
  for (size_t z = 0; z < 40; ++z)
    for (size_t y = 0; y < 40; ++y)
      for (size_t x = 0; x < 60; ++x) {
        if (Eigen::Vector3d(x + 0.5 - 15, y + 0.5 - 20, z + 0.5 - 20).norm() < 9) v.labels(z, y, x) = 1;
        if (x >= 35 && x < 55 && y >= 5 && y < 35 && z == 20) v.labels(z, y, x) = 2;  // 600 voxels, 1 thick
        if (x >= 40 && x < 42 && y >= 2 && y < 4 && z >= 30 && z < 32) v.labels(z, y, x) = 3;  // 8 voxels
        if (Eigen::Vector3d(x + 0.5 - 50, y + 0.5 - 20, z + 0.5 - 3).norm() < 7) v.labels(z, y, x) = 4;  // cut at z = 0
      }
  v.voxel_size = h;
  v.voxel_size_zyx = {h, h, h};
  io::count_labels(v);
  const std::string labels = (dir / "labels.h5").string();
  io::write_labels(labels, v, info());

  EdtBuildOptions o;
  const std::string out = (dir / "grains.h5").string();
  const EdtBuildReport rep = edt_build(o, labels, out, info());
  EXPECT_EQ(rep.grains, 2u);
  EXPECT_EQ(rep.failed, 1u);
  EXPECT_EQ(rep.skipped_small, 1u);
  EXPECT_EQ(rep.skipped, 2u);
  const io::GrainTable t = io::read_grains(out);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.id[0], 1u);
  EXPECT_EQ(t.id[1], 4u);
  EXPECT_EQ(t.touches_edge[0], 0);
  EXPECT_EQ(t.touches_edge[1], 1);
  ASSERT_EQ(t.skipped_id.size(), 2u);
  EXPECT_EQ(t.skipped_id[0], 2u);
  EXPECT_EQ(t.skipped_voxel_count[0], 600u);
  EXPECT_NE(t.skipped_reason[0].find("build failed"), std::string::npos) << t.skipped_reason[0];
  EXPECT_EQ(t.skipped_id[1], 3u);
  EXPECT_NE(t.skipped_reason[1].find("min_voxels"), std::string::npos) << t.skipped_reason[1];
  EXPECT_EQ(io::level_set_names(io::level_set_path(out)).size(), 2u);
  EXPECT_TRUE(fs::exists(sizes_path(out, ".csv")));

  o.strict = true;
  try {
    edt_build(o, labels, (dir / "strict.h5").string(), info());
    ADD_FAILURE() << "strict: the plate should have failed the run";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("grain 2 (600 voxels"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "strict.h5"));

  o.strict = false;
  o.border = "drop";
  o.min_diameter_relative = 0;
  const EdtBuildReport dropped = edt_build(o, labels, (dir / "dropped.h5").string(), info());
  EXPECT_EQ(dropped.grains, 1u);
  EXPECT_EQ(dropped.skipped_border, 1u);
  // The relative rule: below 0.9 of the median diameter (the plate's 600 voxels set the median
  // of the three present labels above the speck) drops the small cut grain as well as the speck.
  o.border = "flag";
  o.min_diameter_relative = 0.99;
  const EdtBuildReport rel = edt_build(o, labels, (dir / "relative.h5").string(), info());
  EXPECT_GE(rel.skipped_small, 2u);
}

// The size summary: d10, d50, d90 by volume of the built grains, in log-linear interpolation.
TEST(RealGrains, SizePercentilesAreByVolume) {
  SizeDistribution s;
  // Nine grains of 1 unit of volume and one of 91: 91 % of the volume is in the big one.
  for (int i = 0; i < 10; ++i) {
    s.id.push_back(i + 1);
    s.voxel_count.push_back(i < 9 ? 1000 : 91000);
    s.diameter.push_back(i < 9 ? 1e-4 : 4.5e-4);
    s.touches_edge.push_back(0);
    s.reason.push_back("");
  }
  s.id.push_back(11);
  s.voxel_count.push_back(5);
  s.diameter.push_back(1e-5);
  s.touches_edge.push_back(0);
  s.reason.push_back("fewer than min_voxels (30)");
  const SizeSummary sum = summarise(s);
  EXPECT_EQ(sum.built, 10u);
  EXPECT_EQ(sum.skipped, 1u);
  EXPECT_DOUBLE_EQ(sum.d_min, 1e-5);
  EXPECT_DOUBLE_EQ(sum.d_max, 4.5e-4);
  // 9 % of the volume is finer than 1e-4 m (the nine small grains); between 1e-4 and 4.5e-4 m the
  // curve runs linearly in log d to 100 %.
  auto expected = [](double f) { return 1e-4 * std::pow(4.5, (f - 0.09) / 0.91); };
  EXPECT_NEAR(sum.d10 / expected(0.1), 1.0, 1e-12);
  EXPECT_NEAR(sum.d50 / expected(0.5), 1.0, 1e-12);
  EXPECT_NEAR(sum.d90 / expected(0.9), 1.0, 1e-12);
}

// Primitives keep their nominal surface: a box of half-height 0.3 mm, sampled from its exact
// distance, has φ = 0 on its faces to within 2 % of a voxel (1 µm at 20 voxels per diameter),
// where the volume shift of a smoothed raster put them 8.9 µm (3 %) out. What remains is the
// shift that holds the mass to the exact volume against the smoothed Heaviside's excess over the
// sharp edges (+0.4 % of the volume unshifted: 0.5 µm, 1.1 % of a voxel). A sphere has φ = 0 at
// its radius within 2 % of a voxel (trilinear interpolation of |x| − R, twice: onto the body
// grid and at the query, errs by up to h²/(8R) each, 1.25 % of a voxel here), and both enclose
// their exact volume (1e-6, the shift's tolerance).
TEST(RealGrains, PrimitivesKeepTheirNominalSurface) {
  const Eigen::Vector3d e(0.5e-3, 0.4e-3, 0.3e-3);
  const GrainShape box = make_box(e, 20);
  const double h = std::cbrt(6 * 8 * e.prod() / kPi) / 20;
  const Eigen::Matrix3d R = box.orientation.toRotationMatrix();
  for (int a = 0; a < 3; ++a)
    for (double sign : {-1.0, 1.0}) {
      Eigen::Vector3d face = Eigen::Vector3d::Zero();
      face[a] = sign * e[a];
      const Eigen::Vector3d body = R.transpose() * (face - box.centroid);
      EXPECT_NEAR(box.phi.value(body), 0.0, 0.02 * h) << "face " << a << " " << sign;
    }
  EXPECT_NEAR(box.volume / (8 * e.prod()), 1.0, 1e-6);
  EXPECT_LT(std::abs(box.volume_shift), 0.02 * h);
  const double r = 0.425e-3;
  const GrainShape ball = make_sphere(r, 20);
  const double hs = 2 * r / 20;
  for (const Eigen::Vector3d u : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0.6, 0.8), Eigen::Vector3d(-0.48, 0.6, -0.64)})
    EXPECT_NEAR(ball.phi.value(ball.orientation.toRotationMatrix().transpose() * (r * u - ball.centroid)), 0.0, 0.02 * hs);
  EXPECT_NEAR(ball.volume / (4.0 / 3.0 * kPi * r * r * r), 1.0, 1e-6);
}
