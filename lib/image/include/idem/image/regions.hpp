// Operations on a labelled volume (0 = pore, 1..n = grains) after the watershed: the region
// adjacency graph (shared interface areas), the merge of over-segmented fragments, and the
// final clean-up (minimum volume, grains cut by the image border, consecutive relabelling).
//
// Over-segmentation follows the criterion of SPAM's label.detectOverSegmentation (Stamati et
// al. 2020, "spam: Software for Practical Analysis of Materials", JOSS 5:2286): two touching
// grains meet over a small contact patch, while two pieces of one grain cut by a spurious
// watershed share a face as wide as the grain. The contact ratio of two neighbouring labels is
//
//     ratio(a, b) = A_ab / (pi r_s^2),   r_s = (3 V_s / (4 pi))^(1/3),
//
// the interface area A_ab over the cross-section of the equivalent sphere of the smaller one
// (volume V_s). Counting voxel faces alone misjudges a digital plane by its orientation: a plane
// of unit normal n crosses |n|_1 voxel faces per unit area (1 to sqrt(3)), while the voxels with a
// face on it number |n|_inf per unit area on each side (1 to 1/sqrt(3)). Their geometric mean,
//
//     A_ab = sqrt(F_ab * B_ab / 2),
//
// with F_ab the shared faces and B_ab the voxels of a or b that have a face neighbour in the
// other, is within 10 % of the true area for every orientation (exact for the axis and the
// diagonal planes). Equal spheres pressed together by 5 % of their diameter give ratio 0.1; a
// sphere cut through its middle gives 2^(2/3) = 1.59, and a cap a third of the radius high about
// 3. Pairs at or above the threshold are merged greedily, the highest ratio first, the ratios of
// the merged region recomputed each time (its interfaces are the sums of its parts').
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "idem/core/array3.hpp"

namespace idem::image {

struct Interface {
  std::uint64_t faces = 0;   // F: shared voxel faces (6-neighbour pairs)
  std::uint64_t voxels = 0;  // B: voxels of either label with a face neighbour in the other
};

struct RegionGraph {
  std::vector<std::uint64_t> volume;    // voxels of each label (index = label; [0] counts pore)
  std::vector<std::uint8_t> on_border;  // 1 if the label has a voxel on a face of the volume
  // Interfaces between labels a < b, both non-zero, sorted by (a, b).
  std::vector<std::pair<std::pair<std::uint32_t, std::uint32_t>, Interface>> interfaces;
};

// Labels must be <= max_label. Parallel over slabs of slices; the counts are exact. Without
// `with_interfaces`, only volumes and border flags are filled (cheaper).
RegionGraph region_graph(const Array3<std::uint32_t>& labels, std::uint32_t max_label, bool with_interfaces = true);

// A_ab above, in voxel faces (voxel_size^2).
double interface_area(const Interface& interface);

// ratio(a, b) above, from the interface and the smaller volume (voxels).
double contact_ratio(const Interface& interface, std::uint64_t smaller_volume);

// Merges labels whose contact ratio is >= min_ratio (0 or less: nothing is merged), rewriting
// `labels` in place (a merged pair keeps the smaller id; ids are not made consecutive).
// Returns the number of merges.
std::uint32_t merge_over_segmented(Array3<std::uint32_t>& labels, std::uint32_t max_label, double min_ratio);

struct CleanupCounts {
  std::uint32_t kept = 0;
  std::uint32_t dropped_small = 0;   // fewer voxels than the minimum
  std::uint32_t dropped_border = 0;  // touching a face of the volume (when asked)
};

// Sets to 0 the grains of fewer than `min_voxels` voxels and, when `drop_border`, those with a
// voxel on a face of the volume; renumbers the rest 1..kept in raster order of their first voxel.
CleanupCounts drop_and_relabel(Array3<std::uint32_t>& labels, std::uint32_t max_label, std::uint64_t min_voxels,
                               bool drop_border);

}  // namespace idem::image
