// CT stacks as 2D image slices (TIFF or PNG, 8 or 16 bit), through OpenCV.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "idem/core/array3.hpp"

namespace idem::image {

// Writes slice_0000.tif ... into `folder` (which must exist), 16-bit, deflate-compressed.
void write_tiff_stack(const std::filesystem::path& folder, const Array3<std::uint16_t>& volume,
                      const std::string& prefix = "slice_");

}  // namespace idem::image
