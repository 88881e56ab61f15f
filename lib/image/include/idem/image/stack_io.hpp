// Reading CT volumes: a folder of 2D slices (TIFF or PNG, 8 or 16 bit, in natural name order),
// a multi-page TIFF, or a 3D dataset in an HDF5 file. Images are decoded by OpenCV
// (cv::imread / cv::imreadmulti with IMREAD_UNCHANGED), HDF5 through idem's h5 layer.
//
// Reading is in two steps so that a caller can check the cost before paying it: probe_stack()
// finds out what the input is, its shape and its metadata from the first slice or the dataset's
// header alone; read_stack() then reads the whole volume. Every problem is an IoError or a
// SchemaError (exit 2) that names the file and says what is wrong with it.
//
// Volumes are held as 16-bit intensities: 8- and 16-bit images and unsigned 8/16-bit HDF5
// datasets keep their values; other HDF5 types (signed or wider integers, floats) are mapped
// linearly from their [min, max] onto 0..65535, and CtImage records the map back.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "idem/core/array3.hpp"

namespace idem::image {

enum class StackKind { kSliceFolder, kImageFile, kHdf5 };

struct StackSource {
  StackKind kind = StackKind::kSliceFolder;
  std::string path;                       // the input as given
  std::vector<std::string> slices;        // kSliceFolder: the slice files, in order
  std::string dataset;                    // kHdf5: the dataset read ("/image")
  std::array<std::size_t, 3> shape{};     // nz, ny, nx (voxels)
  int bits = 16;                          // bits per stored sample (8 or 16 for images)
  bool rescaled = false;                  // kHdf5: values are mapped from [min, max] to 0..65535
  double voxel_size = 0;                  // m, from the file (HDF5 attribute voxel_size); 0: none
  // Bytes per voxel that reading needs on top of the 16-bit volume itself (for memory estimates).
  double read_overhead_per_voxel = 0;
  // "128 slices of 128 x 128 voxels, 16-bit TIFF" and the like, for messages.
  std::string describe() const;
};

struct CtImage {
  Array3<std::uint16_t> image;  // [z][y][x]
  // The input's intensity of a stored value v is offset + scale * v.
  double offset = 0, scale = 1;
};

// What `path` is: a folder of slices, an image file (multi-page TIFF; a PNG or single-page TIFF
// is a one-slice stack) or an HDF5 file (by content, whatever its extension). For HDF5, `dataset`
// names the 3D dataset; empty: "/image" if present, else the only 3D dataset in the file.
// Reads at most the first slice.
StackSource probe_stack(const std::string& path, const std::string& dataset = "");

// Reads the whole volume described by `source` (slices in parallel).
CtImage read_stack(const StackSource& source);

// Natural order of file names: runs of digits compare as numbers, so slice_9 < slice_10.
bool natural_less(const std::string& a, const std::string& b);

}  // namespace idem::image
