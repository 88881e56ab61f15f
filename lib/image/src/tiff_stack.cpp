#include "idem/image/tiff_stack.hpp"

#include <cstdio>
#include <opencv2/imgcodecs.hpp>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"

namespace idem::image {

void write_tiff_stack(const std::filesystem::path& folder, const Array3<std::uint16_t>& volume,
                      const std::string& prefix) {
  // Adobe deflate (8) with OpenCV's defaults; no timestamps are written, so files are reproducible.
  const std::vector<int> params = {cv::IMWRITE_TIFF_COMPRESSION, 8};
  const int digits = volume.nz() > 10000 ? 6 : 4;
  for (size_t z = 0; z < volume.nz(); ++z) {
    char name[64];
    std::snprintf(name, sizeof name, "%s%0*zu.tif", prefix.c_str(), digits, z);
    const cv::Mat slice(static_cast<int>(volume.ny()), static_cast<int>(volume.nx()), CV_16UC1,
                        const_cast<std::uint16_t*>(volume.slice(z)));
    const auto path = folder / name;
    bool ok = false;
    try {
      ok = cv::imwrite(path.string(), slice, params);
    } catch (const cv::Exception& e) {
      throw IoError(cat("cannot write '", path.string(), "': ", e.what()));
    }
    if (!ok) throw IoError(cat("cannot write '", path.string(), "'"));
  }
}

}  // namespace idem::image
