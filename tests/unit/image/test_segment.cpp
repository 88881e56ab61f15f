// The segment stage against known answers: histogram thresholds on synthetic histograms, hole
// filling on a built cavity, the watershed on two overlapping balls, the contact-ratio merge on
// a ball cut in two, determinism across thread counts, the input readers (slices, multi-page
// TIFF, HDF5), the memory check, and the shipped sand sample against its ground truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <unordered_map>

#include "idem/core/error.hpp"
#include "idem/core/parallel.hpp"
#include "idem/core/strings.hpp"
#include "idem/core/random.hpp"
#include "idem/image/denoise.hpp"
#include "idem/image/edt.hpp"
#include "idem/image/regions.hpp"
#include "idem/image/segment.hpp"
#include "idem/image/synthetic_ct.hpp"
#include "idem/image/threshold.hpp"
#include "idem/image/watershed.hpp"
#include "idem/io/h5.hpp"

using namespace idem;
namespace fs = std::filesystem;

namespace {

const std::string kSample = std::string(IDEM_SOURCE_DIR) + "/data_samples/sand_ct";

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(IDEM_BINARY_DIR) / "test-work" / "test_segment" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// Counts of a Gaussian mode: n * N(v; mean, sd) per bin.
void add_mode(std::vector<std::uint64_t>& h, double mean, double sd, double n) {
  for (std::size_t v = 0; v < h.size(); ++v) {
    const double z = (static_cast<double>(v) - mean) / sd;
    h[v] += static_cast<std::uint64_t>(std::llround(n * std::exp(-0.5 * z * z) / (sd * 2.5066282746310002)));
  }
}

// A volume with balls of bright intensity on a dark background.
struct Ball {
  double z, y, x, r;
};
Array3<std::uint8_t> ball_mask(std::size_t nz, std::size_t ny, std::size_t nx, const std::vector<Ball>& balls) {
  Array3<std::uint8_t> m(nz, ny, nx, 0);
  for (std::size_t z = 0; z < nz; ++z)
    for (std::size_t y = 0; y < ny; ++y)
      for (std::size_t x = 0; x < nx; ++x)
        for (const Ball& b : balls) {
          const double dz = z - b.z, dy = y - b.y, dx = x - b.x;
          if (dz * dz + dy * dy + dx * dx <= b.r * b.r) m(z, y, x) = 1;
        }
  return m;
}

image::CtImage image_of(const Array3<std::uint8_t>& mask, std::uint64_t seed, double noise = 800) {
  image::CtImage ct;
  ct.image = Array3<std::uint16_t>(mask.nz(), mask.ny(), mask.nx());
  for (std::size_t i = 0; i < mask.size(); ++i) {
    const double v = (mask.data()[i] ? 40000.0 : 15000.0) + noise * hashed_normal(seed, i, 0, 0);
    ct.image.data()[i] = static_cast<std::uint16_t>(std::clamp(std::round(v), 0.0, 65535.0));
  }
  return ct;
}

struct Scores {
  std::size_t true_grains = 0, found = 0, matched = 0;
  double mean_iou = 0;
};

// Each true grain is matched to the predicted label with which it overlaps most.
Scores score(const io::LabelVolume& truth, const io::LabelVolume& found) {
  std::unordered_map<std::uint64_t, std::uint64_t> overlap;
  std::map<std::uint32_t, std::uint64_t> tv, fv;
  for (std::size_t i = 0; i < truth.labels.size(); ++i) {
    const std::uint32_t t = truth.labels.data()[i], p = found.labels.data()[i];
    if (t) ++tv[t];
    if (p) ++fv[p];
    if (t && p) ++overlap[(std::uint64_t(t) << 32) | p];
  }
  std::map<std::uint32_t, std::pair<std::uint32_t, std::uint64_t>> best;
  for (const auto& [k, c] : overlap) {
    auto& b = best[static_cast<std::uint32_t>(k >> 32)];
    const std::uint32_t p = static_cast<std::uint32_t>(k & 0xffffffffu);
    if (c > b.second || (c == b.second && p < b.first)) b = {p, c};
  }
  Scores s;
  s.true_grains = tv.size();
  s.found = fv.size();
  double sum = 0;
  for (const auto& [t, v] : tv) {
    double iou = 0;
    const auto it = best.find(t);
    if (it != best.end()) {
      const double c = static_cast<double>(it->second.second);
      iou = c / (static_cast<double>(v + fv[it->second.first]) - c);
    }
    sum += iou;
    if (iou >= 0.8) ++s.matched;
  }
  s.mean_iou = s.true_grains ? sum / s.true_grains : 0;
  return s;
}

std::uint32_t label_at(const Array3<std::uint32_t>& l, double z, double y, double x) {
  return l(static_cast<std::size_t>(z), static_cast<std::size_t>(y), static_cast<std::size_t>(x));
}

}  // namespace

// ------------------------------------------------------------------------------ thresholds

TEST(Threshold, OtsuLandsBetweenTheModes) {
  // Equal modes: the threshold is near the midpoint.
  std::vector<std::uint64_t> h(65536, 0);
  add_mode(h, 14000, 1500, 1e6);
  add_mode(h, 42000, 1500, 1e6);
  int t = image::otsu_threshold(h);
  EXPECT_GT(t, 14000 + 3 * 1500);
  EXPECT_LT(t, 42000 - 3 * 1500);
  EXPECT_NEAR(t, 28000, 1500);
  // Unequal weights and widths: still strictly between the modes.
  std::fill(h.begin(), h.end(), 0);
  add_mode(h, 9000, 1000, 3e6);
  add_mode(h, 30000, 4000, 5e5);
  t = image::otsu_threshold(h);
  EXPECT_GT(t, 9000 + 3 * 1000);
  EXPECT_LT(t, 30000);
  // Two separated spikes: the criterion is flat over the empty gap; its middle is taken.
  std::fill(h.begin(), h.end(), 0);
  h[100] = 500;
  h[900] = 700;
  EXPECT_EQ(image::otsu_threshold(h), 499);
  // Nothing to separate.
  std::fill(h.begin(), h.end(), 0);
  h[7] = 10;
  EXPECT_EQ(image::otsu_threshold(h), -1);
}

TEST(Threshold, PorosityThresholdHitsTheTargetWithinOneBin) {
  std::vector<std::uint64_t> h(65536, 0);
  add_mode(h, 15000, 2500, 4e6);
  add_mode(h, 41000, 3000, 6e6);
  for (double target : {0.02, 0.25, 0.4, 0.55, 0.9}) {
    const int t = image::porosity_threshold(h, target);
    const double got = image::pore_fraction(h, t);
    // Within one bin: the target lies between the pore fractions of the neighbouring thresholds.
    EXPECT_LE(image::pore_fraction(h, t - 1), target + 1e-12) << target;
    EXPECT_GE(image::pore_fraction(h, t + 1), target - 1e-12) << target;
    EXPECT_LE(std::abs(got - target), static_cast<double>(std::max(h[t], h[t + 1])) / 1e7) << target;
  }
  // On an image: the binarised volume has the porosity asked for, within one bin's share.
  Array3<std::uint16_t> img(16, 32, 32);
  Rng rng(3);
  for (auto& v : img.storage()) v = static_cast<std::uint16_t>(rng.uniform(1000, 60000));
  const auto hist = image::histogram16(img);
  const int t = image::porosity_threshold(hist, 0.37);
  const auto mask = image::binarise(img, t);
  std::size_t pore = 0;
  for (auto m : mask.storage()) pore += m == 0;
  EXPECT_NEAR(static_cast<double>(pore) / img.size(), 0.37, static_cast<double>(hist[t] + 1) / img.size());
}

TEST(Threshold, FillHolesFillsAnEnclosedCavityButNotAPoreOpenToTheBorder) {
  // A solid block with two spherical cavities: one enclosed, one joined to the x = 0 face by a
  // straight tunnel one voxel wide.
  Array3<std::uint8_t> m(24, 24, 40, 1);
  std::size_t enclosed = 0;
  for (std::size_t z = 0; z < m.nz(); ++z)
    for (std::size_t y = 0; y < m.ny(); ++y)
      for (std::size_t x = 0; x < m.nx(); ++x) {
        const double dz = z - 12.0, dy = y - 12.0;
        const double d1 = dz * dz + dy * dy + (x - 28.0) * (x - 28.0);
        const double d2 = dz * dz + dy * dy + (x - 10.0) * (x - 10.0);
        if (d1 <= 16) {
          m(z, y, x) = 0;
          ++enclosed;
        }
        if (d2 <= 16 || (z == 12 && y == 12 && x <= 10)) m(z, y, x) = 0;
      }
  const Array3<std::uint8_t> before = m;
  EXPECT_EQ(image::fill_holes(m, 26), enclosed);
  EXPECT_EQ(m(12, 12, 28), 1);   // the enclosed cavity is solid now
  EXPECT_EQ(m(12, 12, 10), 0);   // the open one is not
  EXPECT_EQ(m(12, 12, 0), 0);    // nor its tunnel
  for (std::size_t i = 0; i < m.size(); ++i)
    if (before.data()[i]) {
      ASSERT_EQ(m.data()[i], 1);  // solid stays solid
    }
  // Dual connectivity: a pocket that reaches the open pore only through a voxel edge is a hole
  // for 26-connected grains (its pore is 6-connected) and open for 6-connected grains.
  Array3<std::uint8_t> e(7, 7, 7, 1);
  for (std::size_t x = 0; x <= 3; ++x) e(3, 3, x) = 0;  // tunnel from the face to (3, 3, 3)
  e(3, 4, 4) = 0;                                       // diagonal (edge) neighbour of its end
  Array3<std::uint8_t> e6 = e;
  EXPECT_EQ(image::fill_holes(e, 26), 1u);
  EXPECT_EQ(e(3, 4, 4), 1);
  EXPECT_EQ(image::fill_holes(e6, 6), 0u);
}

TEST(Denoise, NoiseEstimateAndFiltersOnAFlatImageWithAnEdge) {
  // Two flat halves (20000 | 40000) with white noise of sd 1200.
  Array3<std::uint16_t> img(8, 64, 64);
  for (std::size_t z = 0; z < 8; ++z)
    for (std::size_t y = 0; y < 64; ++y)
      for (std::size_t x = 0; x < 64; ++x)
        img(z, y, x) = static_cast<std::uint16_t>((x < 32 ? 20000 : 40000) + 1200 * hashed_normal(9, z, y, x));
  EXPECT_NEAR(image::estimate_noise_sigma(img), 1200, 120);
  auto sd_left = [](const Array3<std::uint16_t>& a) {  // away from the edge
    double s = 0, s2 = 0, n = 0;
    for (std::size_t z = 0; z < a.nz(); ++z)
      for (std::size_t y = 4; y < 60; ++y)
        for (std::size_t x = 4; x < 26; ++x) {
          s += a(z, y, x);
          s2 += double(a(z, y, x)) * a(z, y, x);
          ++n;
        }
    return std::sqrt(s2 / n - (s / n) * (s / n));
  };
  Array3<std::uint16_t> med = img, nlm = img;
  image::median_filter_slices(med, 3);
  image::nlmeans_filter_slices(nlm, 1200);
  EXPECT_LT(sd_left(med), 0.7 * sd_left(img));
  EXPECT_LT(sd_left(nlm), 0.5 * sd_left(img));
  // Both keep the edge where it was.
  for (auto* a : {&med, &nlm}) {
    EXPECT_LT((*a)(4, 32, 30), 30000);
    EXPECT_GT((*a)(4, 32, 33), 30000);
  }
}

TEST(Segment, OptionsCheckThemselves) {
  {
    config::Document doc;
    image::SegmentOptions o;
    config::Section root = doc.root();
    o.read(root);
    EXPECT_EQ(o.threshold, "otsu");
    EXPECT_EQ(o.connectivity, 26);
    EXPECT_EQ(o.marker_h, 0.2);
    EXPECT_EQ(o.merge_ratio, 1.0);
  }
  auto fails = [](const std::vector<std::string>& sets) {
    config::Document doc;
    for (const auto& s : sets) doc.apply_set(s);
    image::SegmentOptions o;
    config::Section root = doc.root();
    try {
      o.read(root);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(fails({"segment.threshold=value"}).find("threshold_value is not given"), std::string::npos);
  EXPECT_NE(fails({"segment.threshold=porosity"}).find("target_porosity is not given"), std::string::npos);
  EXPECT_NE(fails({"segment.connectivity=18"}).find("value 18 is out of range; allowed: 6 or 26"), std::string::npos);
  // The same words for options set in code.
  image::SegmentOptions bad;
  bad.connectivity = 18;
  try {
    bad.check();
    ADD_FAILURE() << "connectivity 18 accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "segment.connectivity: value 18 is out of range; allowed: 6 or 26");
  }
  EXPECT_NE(fails({"segment.threshold=triangle"}).find("otsu"), std::string::npos);
  EXPECT_EQ(fails({"segment.threshold=porosity", "segment.target_porosity=0.35"}), "");
}

// ------------------------------------------------------------------------------- watershed

TEST(Watershed, SplitsTwoOverlappingBalls) {
  // Radius 9, centres 14 apart: the balls overlap by 4 voxels, a neck of radius about 5.7.
  const auto mask = ball_mask(32, 32, 52, {{16, 16, 19, 9}, {16, 16, 33, 9}});
  const Array3<float> d = image::distance_map(mask);
  for (int connectivity : {6, 26}) {
    std::uint32_t n = 0;
    Array3<std::uint32_t> labels = image::h_maxima_markers(d, 1.0, connectivity, &n);
    EXPECT_EQ(n, 2u) << connectivity;
    image::watershed_from_markers(d, labels, connectivity);
    const std::uint32_t a = label_at(labels, 16, 16, 19), b = label_at(labels, 16, 16, 33);
    EXPECT_NE(a, 0u);
    EXPECT_NE(b, 0u);
    EXPECT_NE(a, b);
    // Every solid voxel is labelled, pore is not; the split is at the neck (x = 26).
    for (std::size_t z = 0; z < mask.nz(); ++z)
      for (std::size_t y = 0; y < mask.ny(); ++y)
        for (std::size_t x = 0; x < mask.nx(); ++x) {
          const std::uint32_t l = labels(z, y, x);
          ASSERT_EQ(l != 0, mask(z, y, x) != 0);
          if (l && x < 25) {
            ASSERT_EQ(l, a) << z << " " << y << " " << x;
          }
          if (l && x > 27) {
            ASSERT_EQ(l, b) << z << " " << y << " " << x;
          }
        }
  }
  // The whole pipeline on a noisy image of the same balls finds two grains of the right volume.
  image::SegmentOptions o;
  const auto r = image::segment_image(image_of(mask, 11), 1e-5, o);
  ASSERT_EQ(r.report.grains, 2u);
  std::size_t solid = 0;
  for (auto m : mask.storage()) solid += m;
  EXPECT_NEAR(static_cast<double>(r.labels.voxel_counts[0] + r.labels.voxel_counts[1]), solid, 0.01 * solid);
  EXPECT_NEAR(static_cast<double>(r.labels.voxel_counts[0]), static_cast<double>(r.labels.voxel_counts[1]),
              0.02 * solid);
}

TEST(Watershed, HMaximaDropShallowMaxima) {
  // A ball with a small bump: with h = 0 the bump's maximum is its own marker, with a larger h
  // it is not.
  // Radius 5 at 13 from the centre of a radius-10 ball: a neck of radius 3.4, so the bump's
  // maximum (about 5) stands about 1.5 above the saddle.
  const auto mask = ball_mask(30, 30, 40, {{15, 15, 15, 10}, {15, 15, 28, 5}});
  const Array3<float> d = image::distance_map(mask);
  std::uint32_t n0 = 0, n3 = 0;
  image::h_maxima_markers(d, 0.0, 26, &n0);
  image::h_maxima_markers(d, 3.0, 26, &n3);
  EXPECT_GE(n0, 2u);
  EXPECT_EQ(n3, 1u);
}

TEST(Watershed, MergesABallCutInTwoButNotTwoTouchingBalls) {
  // One ball labelled as two halves: the interface is its full cross-section (ratio ~1.6).
  const auto ball = ball_mask(30, 30, 30, {{15, 15, 15, 11}});
  Array3<std::uint32_t> halves(30, 30, 30, 0);
  for (std::size_t i = 0; i < ball.size(); ++i)
    if (ball.data()[i]) halves.data()[i] = (i % 30) < 15 ? 1 : 2;
  const auto g = image::region_graph(halves, 2);
  ASSERT_EQ(g.interfaces.size(), 1u);
  EXPECT_NEAR(image::contact_ratio(g.interfaces[0].second, std::min(g.volume[1], g.volume[2])),
              std::pow(2.0, 2.0 / 3), 0.15);
  // The same cut along a diagonal plane (x + y + z = const) measures the same: the interface
  // area estimate does not depend on the plane's orientation.
  Array3<std::uint32_t> diagonal(30, 30, 30, 0);
  for (std::size_t z = 0; z < 30; ++z)
    for (std::size_t y = 0; y < 30; ++y)
      for (std::size_t x = 0; x < 30; ++x)
        if (ball(z, y, x)) diagonal(z, y, x) = x + y + z < 45 ? 1 : 2;
  const auto gd = image::region_graph(diagonal, 2);
  ASSERT_EQ(gd.interfaces.size(), 1u);
  const double disc = 3.14159265358979 * 11 * 11;
  EXPECT_NEAR(image::interface_area(gd.interfaces[0].second), disc, 0.12 * disc);
  EXPECT_NEAR(image::interface_area(g.interfaces[0].second), disc, 0.12 * disc);
  EXPECT_EQ(image::merge_over_segmented(halves, 2, 1.0), 1u);
  for (std::size_t i = 0; i < ball.size(); ++i) ASSERT_EQ(halves.data()[i], ball.data()[i] ? 1u : 0u);
  // Two balls pressed 10 % of their radius sum together: a small contact, ratio ~0.2, kept apart.
  const auto two = ball_mask(30, 30, 50, {{15, 15, 14, 10}, {15, 15, 32, 10}});
  Array3<std::uint32_t> pair(30, 30, 50, 0);
  for (std::size_t i = 0; i < two.size(); ++i)
    if (two.data()[i]) pair.data()[i] = (i % 50) < 23 ? 1 : 2;
  const auto g2 = image::region_graph(pair, 2);
  ASSERT_EQ(g2.interfaces.size(), 1u);
  EXPECT_LT(image::contact_ratio(g2.interfaces[0].second, std::min(g2.volume[1], g2.volume[2])), 0.5);
  EXPECT_EQ(image::merge_over_segmented(pair, 2, 1.0), 0u);
}

TEST(Watershed, LabelsAreIdenticalOnOneAndTwoThreads) {
  image::SyntheticCtOptions s;
  s.size = {64, 64, 64};
  s.grain_count = 24;
  s.seed = 7;
  const auto ct = image::generate_synthetic_ct(s);
  image::SegmentOptions o;
  auto run = [&](int threads) {
    set_thread_count(threads);
    image::CtImage img;
    img.image = ct.image;
    return image::segment_image(std::move(img), s.voxel_size, o);
  };
  const auto one = run(1);
  const auto two = run(2);
  set_thread_count(0);
  EXPECT_GT(one.report.grains, 15u);
  EXPECT_EQ(one.report.grains, two.report.grains);
  EXPECT_EQ(one.labels.labels.storage(), two.labels.labels.storage());
  EXPECT_EQ(one.labels.voxel_counts, two.labels.voxel_counts);
}

TEST(Watershed, DropsSmallAndBorderGrainsAndRelabelsConsecutively) {
  Array3<std::uint32_t> l(10, 10, 10, 0);
  for (std::size_t z = 2; z < 6; ++z)
    for (std::size_t y = 2; y < 6; ++y)
      for (std::size_t x = 2; x < 6; ++x) l(z, y, x) = 7;  // 64 voxels inside
  l(8, 8, 8) = 3;                                          // one voxel
  for (std::size_t x = 0; x < 10; ++x) l(0, 9, x) = 5;    // a rod on the border
  Array3<std::uint32_t> a = l;
  auto c = image::drop_and_relabel(a, 7, 2, false);
  EXPECT_EQ(c.kept, 2u);
  EXPECT_EQ(c.dropped_small, 1u);
  EXPECT_EQ(a(0, 9, 0), 1u);  // the rod comes first in raster order
  EXPECT_EQ(a(3, 3, 3), 2u);
  EXPECT_EQ(a(8, 8, 8), 0u);
  c = image::drop_and_relabel(l, 7, 1, true);
  EXPECT_EQ(c.kept, 2u);
  EXPECT_EQ(c.dropped_border, 1u);
  EXPECT_EQ(l(0, 9, 0), 0u);
  EXPECT_EQ(l(3, 3, 3), 1u);
  EXPECT_EQ(l(8, 8, 8), 2u);
}

// ------------------------------------------------------------------------------ the sample

TEST(Segment, SandSampleMatchesItsTruth) {
  image::SegmentOptions o;
  o.voxel_size = 40e-6;
  const auto r = image::segment_path(kSample + "/slices", o);
  const auto truth = io::read_labels(kSample + "/truth.h5");
  const Scores s = score(truth, r.labels);
  const double matched = static_cast<double>(s.matched) / s.true_grains;
  const double count_error =
      (static_cast<double>(s.found) - static_cast<double>(s.true_grains)) / static_cast<double>(s.true_grains);
  std::printf("sand sample: %zu true grains, %zu found (count error %+.1f %%), %.1f %% matched with IoU >= 0.8, "
              "mean IoU %.3f; %u markers, %u merges, porosity %.4f (truth %.4f), threshold %.0f, %.2f s\n",
              s.true_grains, s.found, 100 * count_error, 100 * matched, s.mean_iou, r.report.markers,
              r.report.merges, r.report.porosity, 1.0 - 0.5321283, r.report.threshold_input, r.report.seconds);
  EXPECT_GE(matched, 0.95);
  EXPECT_LE(std::abs(count_error), 0.03);
  EXPECT_EQ(r.labels.voxel_size, 40e-6);
  ASSERT_EQ(r.labels.ids.size(), r.report.grains);
  for (std::size_t i = 0; i < r.labels.ids.size(); ++i) ASSERT_EQ(r.labels.ids[i], i + 1);  // 1..N
  for (auto c : r.labels.voxel_counts) EXPECT_GE(c, static_cast<std::uint64_t>(o.min_grain_voxels));
}

// --------------------------------------------------------------------------------- inputs

TEST(StackIo, NaturalOrderPutsSlice9BeforeSlice10) {
  EXPECT_TRUE(image::natural_less("slice_9.tif", "slice_10.tif"));
  EXPECT_FALSE(image::natural_less("slice_10.tif", "slice_9.tif"));
  EXPECT_TRUE(image::natural_less("slice_0009.tif", "slice_0010.tif"));
  EXPECT_TRUE(image::natural_less("a2b.png", "a2c.png"));
  EXPECT_TRUE(image::natural_less("z1.png", "z1.tif"));
}

TEST(StackIo, MultiPageTiffAnd8BitPngSlicesReadLikeTheFolder) {
  const auto src = image::probe_stack(kSample + "/slices");
  ASSERT_EQ(src.shape[0], 128u);
  EXPECT_EQ(src.bits, 16);
  const auto ct = image::read_stack(src);
  // The first 20 slices as one multi-page TIFF.
  const fs::path dir = scratch("multipage");
  std::vector<cv::Mat> pages;
  for (std::size_t z = 0; z < 20; ++z)
    pages.emplace_back(128, 128, CV_16UC1, const_cast<std::uint16_t*>(ct.image.slice(z)));
  ASSERT_TRUE(cv::imwritemulti((dir / "stack.tif").string(), pages));
  const auto mp = image::probe_stack((dir / "stack.tif").string());
  EXPECT_EQ(mp.kind, image::StackKind::kImageFile);
  EXPECT_EQ(mp.shape, (std::array<std::size_t, 3>{20, 128, 128}));
  const auto mct = image::read_stack(mp);
  EXPECT_TRUE(std::equal(mct.image.data(), mct.image.data() + mct.image.size(), ct.image.data()));
  // 8-bit PNG slices named without zero padding: read in natural order, values kept.
  const fs::path png = scratch("png");
  for (int z = 0; z < 12; ++z) {
    cv::Mat m(8, 10, CV_8UC1, cv::Scalar(z * 10));
    ASSERT_TRUE(cv::imwrite((png / ("s" + std::to_string(z) + ".png")).string(), m));
  }
  const auto ps = image::probe_stack(png.string());
  EXPECT_EQ(ps.bits, 8);
  EXPECT_EQ(ps.shape, (std::array<std::size_t, 3>{12, 8, 10}));
  const auto pct = image::read_stack(ps);
  for (std::size_t z = 0; z < 12; ++z) EXPECT_EQ(pct.image(z, 3, 4), z * 10) << z;
}

TEST(StackIo, Hdf5VolumeCarriesItsVoxelSizeAndFloatsAreRescaled) {
  const auto mask = ball_mask(24, 24, 40, {{12, 12, 11, 7}, {12, 12, 27, 7}});
  const image::CtImage ct = image_of(mask, 5);
  const fs::path dir = scratch("hdf5");
  {
    h5::File f = h5::File::create((dir / "u16.h5").string());
    f.root().write("image", ct.image.data(), {24, 24, 40});
    f.root().set_attr("voxel_size", 25e-6, "image");
    f.commit();
  }
  image::SegmentOptions o;  // no voxel size: the file's is used
  const auto r = image::segment_path((dir / "u16.h5").string(), o);
  EXPECT_EQ(r.report.grains, 2u);
  EXPECT_EQ(r.labels.voxel_size, 25e-6);
  // The same volume as floats (attenuation in 1/m, say) under another name: mapped onto 16
  // bits, and a threshold value given in the file's units still means the same voxels.
  std::vector<float> att(ct.image.size());
  for (std::size_t i = 0; i < att.size(); ++i) att[i] = 0.5f + ct.image.data()[i] * 1e-3f;
  {
    h5::File f = h5::File::create((dir / "f32.h5").string());
    f.root().write("recon/attenuation", att.data(), {24, 24, 40});
    f.commit();
  }
  o.voxel_size = 25e-6;
  o.threshold = "value";
  o.threshold_value = 0.5 + 27500 * 1e-3;
  const auto rf = image::segment_path((dir / "f32.h5").string(), o);  // the only 3D dataset
  EXPECT_EQ(rf.report.grains, 2u);
  EXPECT_NEAR(rf.report.threshold_input, 28.0, 1e-9);
  std::size_t solid = 0;
  for (auto m : mask.storage()) solid += m;
  EXPECT_NEAR(1.0 - rf.report.porosity, static_cast<double>(solid) / mask.size(), 0.002);
}

TEST(StackIo, WrongInputsSayWhatIsWrong) {
  const fs::path dir = scratch("wrong");
  auto message = [](const std::string& path, image::SegmentOptions o) -> std::string {
    try {
      image::segment_path(path, o);
    } catch (const Error& e) {
      return std::to_string(static_cast<int>(e.code())) + " " + e.what();
    }
    return "no error";
  };
  image::SegmentOptions o;
  o.voxel_size = 1e-5;
  EXPECT_NE(message(kSample + "/truth.h5", o).find("2 " + kSample + "/truth.h5: holds 'idem/labels'"),
            std::string::npos);
  fs::create_directories(dir / "empty");
  EXPECT_NE(message((dir / "empty").string(), o).find("holds no slices"), std::string::npos);
  {
    h5::File f = h5::File::create((dir / "flat.h5").string());
    f.root().write("a", std::vector<double>{1, 2, 3});
    f.commit();
  }
  EXPECT_NE(message((dir / "flat.h5").string(), o).find("2 "), std::string::npos);
  EXPECT_NE(message((dir / "flat.h5").string(), o).find("no 3D dataset"), std::string::npos);
  image::SegmentOptions none;  // no voxel size and slices carry none
  EXPECT_NE(message(kSample + "/slices", none).find("1 no voxel size"), std::string::npos);
}

// --------------------------------------------------------------------------------- memory

TEST(Memory, EstimateIsAboutTwelveBytesPerVoxelAndAbsurdVolumesAreRefused) {
  const std::uint64_t n = 1000ull * 1000 * 1000;
  const std::uint64_t b = image::segment_peak_bytes({1000, 1000, 1000});
  EXPECT_GE(b, 12 * n);
  EXPECT_LE(b, 13 * n);
  EXPECT_GT(image::available_memory_bytes(), 0u);
  EXPECT_EQ(idem::format_bytes(41.2e9), "41.2 GB");
  try {
    image::check_memory(image::segment_peak_bytes({16384, 16384, 16384}), 0, "16384^3 voxels");
    FAIL() << "a 16384^3 volume was accepted";
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("needs about 52776.6 GB"), std::string::npos) << m;
    EXPECT_NE(m.find(" available"), std::string::npos) << m;
  }
  EXPECT_THROW(image::check_memory(2'000'000, 1e6, "x"), IoError);
  EXPECT_NO_THROW(image::check_memory(1'000'000, 2e6, "x"));
}

TEST(Memory, HugeHdf5VolumeIsRefusedBeforeAnythingIsRead) {
  // A 16384^3 16-bit dataset with no chunk written: the file is tiny, its shape is not.
  const fs::path dir = scratch("huge");
  const std::string path = (dir / "huge.h5").string();
  {
    const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[3] = {16384, 16384, 16384}, chunk[3] = {64, 64, 64};
    const hid_t space = H5Screate_simple(3, dims, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 3, chunk);
    const hid_t ds = H5Dcreate2(file, "image", H5T_NATIVE_UINT16, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    ASSERT_GE(ds, 0);
    H5Dclose(ds);
    H5Pclose(dcpl);
    H5Sclose(space);
    H5Fclose(file);
  }
  EXPECT_LT(fs::file_size(path), 100000u);
  image::SegmentOptions o;
  o.voxel_size = 1e-6;
  try {
    image::segment_path(path, o);
    FAIL() << "the huge volume was accepted";
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("16384 x 16384 x 16384 voxels) needs about 52776.6 GB"), std::string::npos) << m;
    EXPECT_NE(m.find("available"), std::string::npos) << m;
  }
}
