// labels.h5 (schema idem/labels): a labelled CT volume, 0 = pore, with per-grain voxel counts.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "idem/core/array3.hpp"
#include "idem/io/h5.hpp"

namespace idem::io {

struct LabelVolume {
  Array3<std::uint32_t> labels;  // [z][y][x]
  double voxel_size = 0;         // m (cubic voxels; anisotropic scans keep voxel_size_zyx)
  std::array<double, 3> voxel_size_zyx{0, 0, 0};  // m, per axis
  std::vector<std::uint32_t> ids;        // grain ids present, ascending
  std::vector<std::uint64_t> voxel_counts;  // voxels per id
};

// Counts the voxels of each label (0 excluded) and fills ids and voxel_counts.
void count_labels(LabelVolume& volume);

// Writes labels.h5 atomically; `extra` may add more groups before the file is committed.
void write_labels(const std::string& path, const LabelVolume& volume, const h5::FileInfo& info,
                  const std::function<void(h5::Group& root)>& extra = {});

// Reads labels.h5; SchemaError (exit 2) on a wrong schema or inconsistent contents.
LabelVolume read_labels(const std::string& path);

}  // namespace idem::io
