// The synthetic CT generator: deterministic, thread-count independent, and sand-like.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>

#include "idem/core/error.hpp"
#include "idem/core/parallel.hpp"
#include "idem/image/synthetic_ct.hpp"

using namespace idem;

namespace {
image::SyntheticCtOptions small() {
  image::SyntheticCtOptions o;
  o.size = {48, 48, 48};
  o.grain_count = 12;
  o.seed = 5;
  return o;
}
}  // namespace

TEST(SyntheticCt, SameSeedGivesIdenticalImagesOnAnyThreadCount) {
  set_thread_count(1);
  const auto a = image::generate_synthetic_ct(small());
  set_thread_count(2);
  const auto b = image::generate_synthetic_ct(small());
  set_thread_count(0);
  EXPECT_EQ(a.image.storage(), b.image.storage());
  EXPECT_EQ(a.truth.labels.storage(), b.truth.labels.storage());
  auto o = small();
  o.seed = 6;
  const auto c = image::generate_synthetic_ct(o);
  EXPECT_NE(a.image.storage(), c.image.storage());
}

TEST(SyntheticCt, GrainsAreWhereTheTruthSaysAndTouch) {
  const auto ct = image::generate_synthetic_ct(small());
  ASSERT_EQ(ct.truth.ids.size(), 12u);
  // Grain voxels are bright and pore voxels dark: mean intensities sit near the set levels
  // (0.66 and 0.22 of 65535) within the blur, drift and cupping allowances (±0.1).
  double solid = 0, pore = 0;
  size_t ns = 0, np = 0;
  for (size_t i = 0; i < ct.image.size(); ++i) {
    if (ct.truth.labels.storage()[i]) {
      solid += ct.image.storage()[i];
      ++ns;
    } else {
      pore += ct.image.storage()[i];
      ++np;
    }
  }
  EXPECT_NEAR(solid / ns / 65535.0, 0.66, 0.1);
  EXPECT_NEAR(pore / np / 65535.0, 0.22, 0.1);
  // Densely packed with overlapping packing spheres: most grains touch a neighbour.
  EXPECT_GE(ct.touching_grains, 9);
  EXPECT_GT(ct.solid_fraction, 0.3);
  // Each grain's voxel volume is close to its nominal volume (partition by contact faces and
  // the image border remove some; 40% is generous for 12 grains in a small box).
  for (size_t i = 0; i < ct.grains.size(); ++i) {
    const double d = ct.grains[i].diameter / ct.truth.voxel_size;
    const double nominal = 3.14159265358979 / 6 * d * d * d;
    EXPECT_NEAR(ct.truth.voxel_counts[i] / nominal, 1.0, 0.4) << "grain " << ct.grains[i].id;
  }
}

// ---- Real-like scans (issue 17): wide sizes, shells, intragranular pores, dust. ----

namespace {
constexpr double kPi = 3.14159265358979323846;

// Every new feature on, in a 56^3 box of 5 um voxels: grains 8-30 voxels across, dust 2-4.
image::SyntheticCtOptions real_like() {
  auto o = small();
  o.size = {56, 56, 56};
  o.voxel_size = 5e-6;
  o.grain_count = 24;
  o.mean_diameter = 75e-6;
  o.diameter_spread = 0.4;
  o.min_diameter = 40e-6;
  o.max_diameter = 150e-6;
  o.shell_fraction = 0.3;
  o.shell_opening = 0.3;
  o.pores_per_grain = 2;
  o.pore_radius = 0.15;
  o.dust_count = 20;
  o.dust_min_diameter = 10e-6;
  o.dust_max_diameter = 20e-6;
  return o;
}

std::map<std::uint32_t, std::uint64_t> voxel_counts(const image::SyntheticCt& ct) {
  std::map<std::uint32_t, std::uint64_t> n;
  for (size_t i = 0; i < ct.truth.ids.size(); ++i) n[ct.truth.ids[i]] = ct.truth.voxel_counts[i];
  return n;
}

// small() in a roomier box (small() packs with overlaps up to 17%).
image::SyntheticCtOptions roomy() {
  auto o = small();
  o.size = {56, 56, 56};
  return o;
}

std::uint64_t solid_voxels(const image::SyntheticCt& ct) {
  std::uint64_t n = 0;
  for (auto c : ct.truth.voxel_counts) n += c;
  return n;
}
}  // namespace

TEST(SyntheticCtRealLike, SameSeedGivesIdenticalImagesOnAnyThreadCount) {
  set_thread_count(1);
  const auto a = image::generate_synthetic_ct(real_like());
  set_thread_count(2);
  const auto b = image::generate_synthetic_ct(real_like());
  set_thread_count(0);
  EXPECT_EQ(a.image.storage(), b.image.storage());
  EXPECT_EQ(a.truth.labels.storage(), b.truth.labels.storage());
  // All three kinds were made, and pores.
  EXPECT_GT(a.grain_count, 0);
  EXPECT_GT(a.shell_count, 0);
  EXPECT_GT(a.dust_count, 10);
  EXPECT_GT(a.pore_count, 0);
  EXPECT_EQ(a.grain_count + a.shell_count + a.dust_count, static_cast<int>(a.truth.ids.size()));
  // The truncated distribution stays inside its bounds.
  const auto o = real_like();
  for (const auto& g : a.grains) {
    if (g.kind == image::GrainKind::kDust) continue;
    EXPECT_GE(g.diameter, o.min_diameter * (1 - 1e-12));
    EXPECT_LE(g.diameter, o.max_diameter * (1 + 1e-12));
  }
}

// With the features off, their other settings change nothing: they draw from their own streams.
TEST(SyntheticCtRealLike, FeaturesOffLeaveTheDefaultOutput) {
  const auto a = image::generate_synthetic_ct(small());
  auto o = small();
  o.shell_thickness = 0.5;
  o.shell_opening = 0.5;
  o.pore_radius = 0.3;
  o.pore_radius_spread = 0.8;
  o.dust_min_diameter = 0.1e-3;
  o.dust_max_diameter = 0.2e-3;
  const auto b = image::generate_synthetic_ct(o);
  EXPECT_EQ(a.image.storage(), b.image.storage());
  EXPECT_EQ(a.truth.labels.storage(), b.truth.labels.storage());
  // Shells and pores do not move the grains either.
  o.shell_fraction = 0.5;
  o.pores_per_grain = 2;
  const auto c = image::generate_synthetic_ct(o);
  ASSERT_EQ(a.grains.size(), c.grains.size());
  for (size_t i = 0; i < a.grains.size(); ++i) EXPECT_EQ(a.grains[i].centre, c.grains[i].centre);
}

TEST(SyntheticCtRealLike, ShellsAreHollowAndOpenShellsHalved) {
  auto o = roomy();
  o.shell_fraction = 1;
  o.shell_thickness = 0.25;
  const auto closed = image::generate_synthetic_ct(o);
  ASSERT_EQ(closed.shell_count, 12);
  // Inside each shell's cavity, within 0.3 R of its centre (the wall starts at about
  // (1 - 0.25) R times the shape's radius ratio, >= 0.6 R here), the truth is pore.
  const double h = o.voxel_size;
  std::uint64_t inner = 0, inner_pore = 0;
  const auto& L = closed.truth.labels;
  for (const auto& g : closed.grains) {
    const double r = 0.5 * g.diameter / h, c[3] = {g.centre[0] / h, g.centre[1] / h, g.centre[2] / h};
    for (size_t z = 0; z < L.nz(); ++z)
      for (size_t y = 0; y < L.ny(); ++y)
        for (size_t x = 0; x < L.nx(); ++x) {
          const double dx = x + 0.5 - c[0], dy = y + 0.5 - c[1], dz = z + 0.5 - c[2];
          if (dx * dx + dy * dy + dz * dz > 0.09 * r * r) continue;
          ++inner;
          inner_pore += L(z, y, x) == 0;
        }
  }
  ASSERT_GT(inner, 1000u);
  EXPECT_GT(static_cast<double>(inner_pore) / inner, 0.97);
  // A closed shell's wall holds 1 - (1 - t)^3 = 0.58 of the grain's volume (less where
  // neighbours cut it): the shells' voxels are 0.4-0.75 of their nominal volume.
  const auto counts = voxel_counts(closed);
  double solid = 0, nominal = 0;
  for (const auto& g : closed.grains) {
    const double d = g.diameter / h;
    solid += counts.at(g.id);
    nominal += kPi / 6 * d * d * d;
  }
  EXPECT_GT(solid / nominal, 0.4);
  EXPECT_LT(solid / nominal, 0.75);
  // A plane at the centre (opening 0.5) cuts about half of each shell away.
  o.shell_opening = 0.5;
  const auto half = image::generate_synthetic_ct(o);
  EXPECT_NEAR(static_cast<double>(solid_voxels(half)) / solid_voxels(closed), 0.5, 0.1);
}

TEST(SyntheticCtRealLike, PoresRemoveTheirVolume) {
  auto o = roomy();
  const auto solid = image::generate_synthetic_ct(o);
  o.pores_per_grain = 3;
  o.pore_radius = 0.2;
  const auto porous = image::generate_synthetic_ct(o);
  ASSERT_GT(porous.pore_count, 20);
  EXPECT_EQ(porous.shell_count, 0);
  const double pore_voxels = porous.pore_volume / std::pow(o.voxel_size, 3);
  const double removed = static_cast<double>(solid_voxels(solid)) - static_cast<double>(solid_voxels(porous));
  // Voxel-centre sampling of spheres 2-3 voxels across: within 10% over all the pores.
  EXPECT_NEAR(removed / pore_voxels, 1.0, 0.1) << removed << " voxels removed, pores " << pore_voxels;
  // Each grain keeps its label (and most of its voxels).
  EXPECT_EQ(solid.truth.ids, porous.truth.ids);
}

TEST(SyntheticCtRealLike, DustIsAFewVoxelsAcross) {
  auto o = roomy();
  o.dust_count = 40;  // 80-160 um: 2-4 voxels of 40 um
  const auto ct = image::generate_synthetic_ct(o);
  EXPECT_GE(ct.dust_count, 36);
  EXPECT_EQ(ct.grain_count, 12);
  const auto counts = voxel_counts(ct);
  for (const auto& g : ct.grains) {
    if (g.kind != image::GrainKind::kDust) continue;
    const double d = g.diameter / o.voxel_size;
    EXPECT_GE(d, 2.0 - 1e-9);
    EXPECT_LE(d, 4.0 + 1e-9);
    // The voxels' equal-volume diameter: 1-5 voxels.
    const double dv = std::cbrt(6 * counts.at(g.id) / kPi);
    EXPECT_GE(dv, 1.0) << "dust " << g.id;
    EXPECT_LE(dv, 5.0) << "dust " << g.id;
  }
}

TEST(SyntheticCtRealLike, WideSizeDistributionHasItsSpreadAndBounds) {
  auto o = small();
  o.size = {80, 80, 80};
  o.grain_count = 200;
  o.mean_diameter = 0.4e-3;  // 10 voxels
  o.diameter_spread = 0.5;
  o.max_diameter = 2.0e-3;   // +3.2 sd: leaves the spread as it is
  o.seed = 11;
  const auto ct = image::generate_synthetic_ct(o);
  ASSERT_GE(ct.grains.size(), 190u);
  // ln d of the truth grains: sd near the setting (sampling sd 0.5 / sqrt(400) = 0.025).
  auto sd = [](const std::vector<double>& v) {
    double m = 0, s2 = 0;
    for (double x : v) m += x / v.size();
    for (double x : v) s2 += (x - m) * (x - m) / v.size();
    return std::sqrt(s2);
  };
  const auto counts = voxel_counts(ct);
  std::vector<double> nominal, measured;
  for (const auto& g : ct.grains) {
    nominal.push_back(std::log(g.diameter / o.voxel_size));
    measured.push_back(std::log(std::cbrt(6 * counts.at(g.id) / kPi)));
    EXPECT_LE(g.diameter, o.max_diameter);
  }
  EXPECT_NEAR(sd(nominal), 0.5, 0.075);
  // From the voxels (contact faces and the border cut some grains): within 0.1.
  EXPECT_NEAR(sd(measured), 0.5, 0.1);
}

// Only ratios of lengths to the voxel size matter: the same scan at 5 um and at 50 um voxels
// with every length x10, and at 0.1 um and 1 mm.
TEST(SyntheticCtRealLike, AnyVoxelSizeGivesTheSameLabels) {
  auto at = [](double voxel) {
    auto o = real_like();  // 5 um voxels
    const double k = voxel / 5e-6;
    o.voxel_size *= k;
    o.mean_diameter *= k;
    o.min_diameter *= k;
    o.max_diameter *= k;
    o.dust_min_diameter *= k;
    o.dust_max_diameter *= k;
    return image::generate_synthetic_ct(o);
  };
  const auto base = at(5e-6);
  for (double voxel : {50e-6, 0.1e-6, 1e-3}) {
    const auto other = at(voxel);
    size_t differ = 0;
    for (size_t i = 0; i < base.truth.labels.size(); ++i)
      differ += base.truth.labels.storage()[i] != other.truth.labels.storage()[i];
    EXPECT_EQ(differ, 0u) << "voxel size " << voxel;
    EXPECT_EQ(base.truth.ids, other.truth.ids);
  }
}

TEST(SyntheticCtRealLike, ImpossibleSettingsAreRejected) {
  auto read = [](const std::string& yaml) {
    config::Document doc;
    doc.merge_text(yaml, "test");
    image::SyntheticCtOptions o;
    auto root = doc.root();
    o.read(root);
  };
  EXPECT_NO_THROW(read("synth_ct:\n  min_diameter: 0.5e-3\n  max_diameter: 1.2e-3\n"));
  // Truncation that keeps almost no draw (the median is 0.88 mm, sd of ln d 0.1).
  EXPECT_THROW(read("synth_ct:\n  min_diameter: 2e-3\n"), ConfigError);
  EXPECT_THROW(read("synth_ct:\n  min_diameter: 1e-3\n  max_diameter: 0.9e-3\n"), ConfigError);
  // Dust below a voxel (40 um).
  EXPECT_THROW(read("synth_ct:\n  dust_count: 5\n  dust_min_diameter: 20e-6\n"), ConfigError);
}

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "idem/io/config.hpp"

// The committed data_samples/sand_ct is what the generator makes from its recorded settings.
TEST(Sample, CommittedTruthAndSlicesMatchRegeneration) {
  const std::string dir = std::string(IDEM_SOURCE_DIR) + "/data_samples/sand_ct";
  config::Document doc;
  doc.merge_file(dir + "/synth_ct.yaml");
  image::SyntheticCtOptions o;
  auto root = doc.root();
  o.read(root);
  doc.check_unused();
  const auto ct = image::generate_synthetic_ct(o);
  const auto truth = io::read_labels(dir + "/truth.h5");
  EXPECT_EQ(truth.labels.storage(), ct.truth.labels.storage());
  EXPECT_EQ(truth.ids, ct.truth.ids);
  EXPECT_EQ(truth.voxel_counts, ct.truth.voxel_counts);
  EXPECT_DOUBLE_EQ(truth.voxel_size, o.voxel_size);
  EXPECT_GE(truth.ids.size(), 100u);
  for (size_t z : {size_t(0), ct.image.nz() / 2, ct.image.nz() - 1}) {
    char name[32];
    std::snprintf(name, sizeof name, "/slices/slice_%04zu.tif", z);
    cv::Mat m = cv::imread(dir + name, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(m.type(), CV_16UC1);
    ASSERT_EQ(static_cast<size_t>(m.cols), ct.image.nx());
    EXPECT_EQ(0, std::memcmp(m.ptr<std::uint16_t>(0), ct.image.slice(z), ct.image.nx() * ct.image.ny() * 2));
  }
}
