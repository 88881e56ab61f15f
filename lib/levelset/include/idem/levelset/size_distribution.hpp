// The grain-size distribution of a labelled scan, as edt-build reports it: one row per label
// (its voxel count, equivalent diameter d = (6·V/π)^(1/3) of its voxels, whether the scan's
// border cuts it, and whether it was built or skipped and why), the percentiles of the built
// grains by volume (d10, d50, d90: the diameters below which 10, 50 and 90 % of the built volume
// lies, as a sieve analysis gives them by mass), and two files:
//   STEM_sizes.csv  one row per label;
//   STEM_sizes.png  counts per size class (classes a factor √2 apart, as a sieve series; built
//                   and skipped labels apart) and the grading curve (percent finer by volume).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace idem::levelset {

struct SizeDistribution {
  std::vector<std::uint32_t> id;
  std::vector<std::uint64_t> voxel_count;
  std::vector<double> diameter;            // m, equivalent diameter of the label's voxels
  std::vector<std::uint8_t> touches_edge;  // 1: cut by the scan's border
  std::vector<std::string> reason;         // "" when built, else why it was skipped
  double voxel_size = 0;                   // m, smallest voxel edge (for diameters in voxels)
};

struct SizeSummary {
  std::size_t built = 0, skipped = 0;
  double d_min = 0, d_max = 0;        // m, over every label
  double d10 = 0, d50 = 0, d90 = 0;   // m, built grains, by volume fraction finer (linear in log d)
};

SizeSummary summarise(const SizeDistribution& sizes);

// grains.h5 -> grains_sizes.csv / grains_sizes.png (`extension` with its dot).
std::string sizes_path(const std::string& grains_path, const std::string& extension);

// Both written atomically; IoError on failure.
void write_size_csv(const std::string& path, const SizeDistribution& sizes);
void write_size_plot(const std::string& path, const SizeDistribution& sizes, const SizeSummary& summary);

}  // namespace idem::levelset
