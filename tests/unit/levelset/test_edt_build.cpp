// The edt-build stage in-process: a labels file with known grains gives grains.h5 rows that
// place them where they are, skips what is too small, refuses empty input, does not depend on
// the thread count, and leaves no half-written pair behind.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "idem/core/error.hpp"
#include "idem/core/parallel.hpp"
#include "idem/io/grains_file.hpp"
#include "idem/io/labels_file.hpp"
#include "idem/io/vdb.hpp"
#include "idem/levelset/edt_build.hpp"
#include "idem/levelset/grain_io.hpp"

using namespace idem;
using namespace idem::levelset;
namespace fs = std::filesystem;

namespace {
constexpr double kVoxel = 40e-6;

fs::path work(const std::string& name) {
  const fs::path p = fs::path(IDEM_BINARY_DIR) / "test-work" / "levelset_edt_build" / name;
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

// Three grains in a 48 x 40 x 64 volume (z, y, x): a sphere (id 4), a rotated ellipsoid (id 9)
// and a 2 x 2 x 2 speck (id 12). Returns the centres (m, lab frame: voxel (z, y, x) centred at
// ((x+½)h, (y+½)h, (z+½)h)).
std::vector<Eigen::Vector3d> write_three_grains(const fs::path& path, const Eigen::Matrix3d& turn,
                                                std::array<double, 3> spacing_zyx = {kVoxel, kVoxel, kVoxel}) {
  io::LabelVolume v;
  v.labels = Array3<std::uint32_t>(48, 40, 64, 0);
  const Eigen::Vector3d sphere(16.3 * kVoxel, 20.1 * kVoxel, 24.2 * kVoxel), ell(45.7 * kVoxel, 19.6 * kVoxel, 23.4 * kVoxel);
  const Eigen::Vector3d semi(14 * kVoxel, 9 * kVoxel, 6 * kVoxel);
  for (size_t z = 0; z < 48; ++z)
    for (size_t y = 0; y < 40; ++y)
      for (size_t x = 0; x < 64; ++x) {
        const Eigen::Vector3d p((x + 0.5) * spacing_zyx[2], (y + 0.5) * spacing_zyx[1], (z + 0.5) * spacing_zyx[0]);
        if ((p - sphere).norm() < 10 * kVoxel) v.labels(z, y, x) = 4;
        if ((turn.transpose() * (p - ell)).cwiseQuotient(semi).norm() < 1) v.labels(z, y, x) = 9;
        if (x >= 60 && x < 62 && y >= 2 && y < 4 && z >= 2 && z < 4) v.labels(z, y, x) = 12;
      }
  v.voxel_size = spacing_zyx[2];
  v.voxel_size_zyx = spacing_zyx;
  io::count_labels(v);
  io::write_labels(path.string(), v, info());
  return {sphere, ell};
}
}  // namespace

TEST(EdtBuild, GrainsComeOutWhereTheyAreWithTheirShape) {
  const fs::path dir = work("three");
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, -1, 2).normalized()).toRotationMatrix();
  const auto centres = write_three_grains(dir / "labels.h5", turn);
  EdtBuildOptions opt;
  const EdtBuildReport r = edt_build(opt, (dir / "labels.h5").string(), (dir / "grains.h5").string(), info());
  EXPECT_EQ(r.grains, 2u);
  EXPECT_EQ(r.skipped, 1u);  // the 8-voxel speck is below min_voxels (30)
  ASSERT_TRUE(fs::exists(dir / "grains.vdb"));
  const io::GrainTable t = io::read_grains((dir / "grains.h5").string());
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.id, (std::vector<std::uint32_t>{4, 9}));
  for (size_t g = 0; g < 2; ++g) {
    const Eigen::Vector3d c(t.centroid[g][0], t.centroid[g][1], t.centroid[g][2]);
    // The centre of mass of the raster of a symmetric body is off its centre by a lattice error
    // of a few hundredths of a voxel (0.06 for this ellipsoid of 14 x 9 x 6 voxels).
    EXPECT_LT((c - centres[g]).norm(), 0.1 * kVoxel) << "grain " << t.id[g];
    EXPECT_GT(t.node_offset[g + 1], t.node_offset[g]);
  }
  // Sphere: V = 4/3 π (10 voxels)³ within the raster's count error (~1 % at 10 voxels per radius).
  EXPECT_NEAR(t.volume[0] / (4.0 / 3.0 * M_PI * std::pow(10 * kVoxel, 3)), 1.0, 0.02);
  // Ellipsoid: body x, y, z are the turned long, middle and short axes.
  const auto& q = t.orientation[1];
  const Eigen::Matrix3d R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  for (int k = 0; k < 3; ++k) EXPECT_GT(std::abs(R.col(k).dot(turn.col(k))), std::cos(2 * M_PI / 180)) << k;
  EXPECT_NEAR(t.axes[1][0] / (14 * kVoxel), 1.0, 0.03);
  EXPECT_NEAR(t.axes[1][2] / (6 * kVoxel), 1.0, 0.03);
  EXPECT_NEAR(t.sphericity_krumbein[1], std::cbrt(9.0 * 6.0 / (14.0 * 14.0)), 0.02);
  // x_lab = centroid + R x_body puts the body-frame nodes back on the ellipsoid in the scan. The
  // distance to it, (f − 1)/|∇f| for f = |A x| (A = diag(1/semi-axes)), stays within half a
  // voxel: a voxel is in the raster when its centre is, so near the tips (curved to a radius
  // c²/a = 2.6 voxels) the digital surface is off by up to half a voxel along the axis; on the
  // flanks it wanders by ~0.15 voxel. (Smoothing, if anything, reduces the largest error.)
  const Eigen::Vector3d semi(14 * kVoxel, 9 * kVoxel, 6 * kVoxel), c1(t.centroid[1][0], t.centroid[1][1], t.centroid[1][2]);
  const Eigen::Vector3d inv = semi.cwiseInverse();
  double worst = 0;
  for (auto n = t.node_offset[1]; n < t.node_offset[2]; ++n) {
    const auto& p = t.node_position[n];
    const Eigen::Vector3d x = turn.transpose() * (c1 + R * Eigen::Vector3d(p[0], p[1], p[2]) - centres[1]);
    const double f = x.cwiseProduct(inv).norm();
    const Eigen::Vector3d grad = x.cwiseProduct(inv).cwiseProduct(inv) / f;
    worst = std::max(worst, std::abs(f - 1) / grad.norm());
  }
  std::printf("ellipsoid nodes: largest distance to the true surface %.3f voxels\n", worst / kVoxel);
  EXPECT_LT(worst, kVoxel / 2);
  // Level sets: one grid per grain, in the body frame, whose nodes sit on its zero level.
  const std::vector<std::string> names = io::level_set_names((dir / "grains.vdb").string());
  EXPECT_EQ(names, (std::vector<std::string>{"grain_4", "grain_9"}));
  const Grid phi = to_grid(io::read_level_set((dir / "grains.vdb").string(), "grain_9"));
  for (auto n = t.node_offset[1]; n < t.node_offset[2]; ++n) {
    const auto& p = t.node_position[n];
    EXPECT_LT(std::abs(phi.value(Eigen::Vector3d(p[0], p[1], p[2]))), 1e-3 * kVoxel);
  }
}

TEST(EdtBuild, SameFilesForAnyThreadCount) {
  const fs::path dir = work("threads");
  write_three_grains(dir / "labels.h5", Eigen::Matrix3d::Identity());
  EdtBuildOptions opt;
  fs::create_directories(dir / "one");
  fs::create_directories(dir / "two");
  set_thread_count(1);
  edt_build(opt, (dir / "labels.h5").string(), (dir / "one" / "grains.h5").string(), info());
  set_thread_count(2);
  edt_build(opt, (dir / "labels.h5").string(), (dir / "two" / "grains.h5").string(), info());
  set_thread_count(0);
  auto bytes = [](const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  EXPECT_TRUE(bytes(dir / "one" / "grains.h5") == bytes(dir / "two" / "grains.h5"));
  // grains.vdb carries a random file UUID (OpenVDB); its grids are identical.
  const auto a = io::read_level_sets((dir / "one" / "grains.vdb").string());
  const auto b = io::read_level_sets((dir / "two" / "grains.vdb").string());
  ASSERT_EQ(a.size(), b.size());
  for (size_t g = 0; g < a.size(); ++g) EXPECT_TRUE(a[g].values == b[g].values) << g;
}

TEST(EdtBuild, AnisotropicVoxels) {
  // Voxels 1.5 times longer along z: the same sphere comes out with the same volume and centre.
  const fs::path dir = work("anisotropic");
  io::LabelVolume v;
  const double hz = 1.5 * kVoxel;
  v.labels = Array3<std::uint32_t>(24, 32, 32, 0);
  const Eigen::Vector3d c(16.2 * kVoxel, 15.9 * kVoxel, 12.1 * hz);
  for (size_t z = 0; z < 24; ++z)
    for (size_t y = 0; y < 32; ++y)
      for (size_t x = 0; x < 32; ++x)
        if ((Eigen::Vector3d((x + 0.5) * kVoxel, (y + 0.5) * kVoxel, (z + 0.5) * hz) - c).norm() < 11 * kVoxel)
          v.labels(z, y, x) = 1;
  v.voxel_size = kVoxel;
  v.voxel_size_zyx = {hz, kVoxel, kVoxel};
  io::count_labels(v);
  io::write_labels((dir / "labels.h5").string(), v, info());
  edt_build(EdtBuildOptions{}, (dir / "labels.h5").string(), (dir / "grains.h5").string(), info());
  const io::GrainTable t = io::read_grains((dir / "grains.h5").string());
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t.volume[0] / (4.0 / 3.0 * M_PI * std::pow(11 * kVoxel, 3)), 1.0, 0.02);
  EXPECT_LT((Eigen::Vector3d(t.centroid[0][0], t.centroid[0][1], t.centroid[0][2]) - c).norm(), 0.1 * kVoxel);
  EXPECT_NEAR(t.sphericity_krumbein[0], 1.0, 0.02);
}

TEST(EdtBuild, EmptyOrTooSmallInputIsAnInputError) {
  const fs::path dir = work("empty");
  io::LabelVolume v;
  v.labels = Array3<std::uint32_t>(8, 8, 8, 0);
  v.voxel_size = kVoxel;
  v.voxel_size_zyx = {kVoxel, kVoxel, kVoxel};
  io::count_labels(v);
  io::write_labels((dir / "labels.h5").string(), v, info());
  try {
    edt_build(EdtBuildOptions{}, (dir / "labels.h5").string(), (dir / "grains.h5").string(), info());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kInput);
    EXPECT_NE(std::string(e.what()).find("holds no grains"), std::string::npos) << e.what();
  }
  v.labels(3, 3, 3) = 7;
  io::count_labels(v);
  io::write_labels((dir / "speck.h5").string(), v, info());
  try {
    edt_build(EdtBuildOptions{}, (dir / "speck.h5").string(), (dir / "grains.h5").string(), info());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kInput);
    EXPECT_NE(std::string(e.what()).find("min_voxels"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "grains.h5"));
  EXPECT_FALSE(fs::exists(dir / "grains.vdb"));
}

TEST(EdtBuild, NeitherFileIsLeftWhenOneCannotBeWritten) {
  // grains.vdb cannot take its final name (a folder is in the way): grains.h5 must not appear
  // either, and no temporary is left behind.
  const fs::path dir = work("blocked");
  write_three_grains(dir / "labels.h5", Eigen::Matrix3d::Identity());
  fs::create_directories(dir / "grains.vdb" / "occupied");
  EXPECT_THROW(edt_build(EdtBuildOptions{}, (dir / "labels.h5").string(), (dir / "grains.h5").string(), info()),
               IoError);
  EXPECT_FALSE(fs::exists(dir / "grains.h5"));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".part-"), std::string::npos) << e.path();
}

TEST(EdtBuild, TheSampleGivesTwoHundredSandGrains) {
  // data_samples/sand_ct/truth.h5: 200 grains, about 22 voxels across, grown from random
  // triaxial ellipsoids with mean b/a = 0.78 and c/b = 0.82 (data_samples/README.md), whose
  // Krumbein sphericity (b/a)^(2/3) (c/b)^(1/3) is 0.79; roughness and contact faces move each
  // grain's own value, not the mean much.
  const fs::path dir = work("sample");
  const std::string labels = std::string(IDEM_SOURCE_DIR) + "/data_samples/sand_ct/truth.h5";
  const EdtBuildReport r = edt_build(EdtBuildOptions{}, labels, (dir / "grains.h5").string(), info());
  const io::GrainTable t = io::read_grains((dir / "grains.h5").string());
  ASSERT_EQ(t.size(), 200u);
  EXPECT_EQ(r.skipped, 0u);
  EXPECT_NEAR(r.mean_sphericity_krumbein, std::pow(0.78, 2.0 / 3.0) * std::cbrt(0.82), 0.03);
  for (size_t g = 0; g < t.size(); ++g) {
    EXPECT_GT(t.sphericity_wadell[g], 0.6) << t.id[g];
    EXPECT_LE(t.sphericity_wadell[g], 1.0) << t.id[g];
    EXPECT_GT(t.roundness_wadell[g], 0.0) << t.id[g];
    EXPECT_LE(t.roundness_wadell[g], 1.0) << t.id[g];
    EXPECT_GE(t.axes[g][0], t.axes[g][1]);
    EXPECT_GE(t.axes[g][1], t.axes[g][2]);
    // Each grain keeps its voxel volume (volume preservation) ...
    EXPECT_NEAR(t.volume[g] / (t.voxel_count[g] * std::pow(40e-6, 3)), 1.0, 1e-6) << t.id[g];
    // ... and has about A / (√3/2 (d/10)²) nodes.
    const double s = 0.1 * t.equivalent_diameter[g];
    EXPECT_EQ(t.node_offset[g + 1] - t.node_offset[g],
              std::max<std::uint64_t>(4, std::llround(t.surface_area[g] / (0.5 * std::sqrt(3.0) * s * s))));
  }
  std::printf("sample: mean Krumbein %.4f, Wadell %.4f, roundness %.4f\n", r.mean_sphericity_krumbein,
              r.mean_sphericity_wadell, r.mean_roundness_wadell);
}
