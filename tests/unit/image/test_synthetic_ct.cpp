// The synthetic CT generator: deterministic, thread-count independent, and sand-like.
#include <gtest/gtest.h>

#include "idem/core/parallel.hpp"
#include <cstring>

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
