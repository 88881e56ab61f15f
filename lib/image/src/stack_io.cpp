// CT volume input: slice folders, multi-page TIFFs (OpenCV) and HDF5 datasets; see stack_io.hpp.
#include "idem/image/stack_io.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/progress.hpp"
#include "idem/core/strings.hpp"
#include "idem/io/h5.hpp"

namespace idem::image {

namespace fs = std::filesystem;

bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i])), db = std::isdigit(static_cast<unsigned char>(b[j]));
    if (da && db) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      // Compare the numbers without leading zeros: longer is larger, else digit by digit.
      std::size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int c = a.compare(is, ie - is, b, js, je - js);
      if (c != 0) return c < 0;
      i = ie;
      j = je;
      continue;
    }
    if (a[i] != b[j]) return a[i] < b[j];
    ++i;
    ++j;
  }
  if (a.size() - i != b.size() - j) return a.size() - i < b.size() - j;
  return a < b;  // equal under the natural order ("01" and "1"): fall back to plain order
}

std::string StackSource::describe() const {
  const std::string dims = cat(shape[2], " x ", shape[1]);
  switch (kind) {
    case StackKind::kSliceFolder:
      return cat(shape[0], " slices of ", dims, " voxels, ", bits, "-bit");
    case StackKind::kImageFile:
      return cat(shape[0], " page", shape[0] == 1 ? "" : "s", " of ", dims, " voxels, ", bits, "-bit");
    case StackKind::kHdf5:
      return cat(path, ":", dataset, ", ", shape[2], " x ", shape[1], " x ", shape[0], " voxels, ", bits, "-bit",
                 rescaled ? " (rescaled to 16 bits)" : "");
  }
  return {};
}

namespace {

bool has_image_extension(const fs::path& p) {
  std::string e = p.extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e == ".tif" || e == ".tiff" || e == ".png";
}

std::string depth_name(int depth) {
  switch (depth) {
    case CV_8U: return "8-bit unsigned";
    case CV_8S: return "8-bit signed";
    case CV_16U: return "16-bit unsigned";
    case CV_16S: return "16-bit signed";
    case CV_32S: return "32-bit integer";
    case CV_32F: return "32-bit float";
    case CV_64F: return "64-bit float";
    default: return "unknown-type";
  }
}

// One 2D image as 8- or 16-bit greyscale; IoError naming the file and what is wrong.
cv::Mat decode_slice(const std::string& path, const cv::Mat& raw) {
  if (raw.empty()) {
    if (!cv::haveImageReader(path))
      throw IoError(cat("cannot read slice '", path, "': not an image (its contents are not TIFF or PNG)"));
    throw IoError(cat("cannot read slice '", path, "': the image cannot be decoded (damaged or truncated file?)"));
  }
  cv::Mat m = raw;
  if (m.channels() == 3 || m.channels() == 4) {
    cv::Mat grey;
    cv::cvtColor(m, grey, m.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
    m = grey;
  } else if (m.channels() != 1) {
    throw IoError(cat("cannot read slice '", path, "': ", m.channels(), " channels; a greyscale image is expected"));
  }
  if (m.depth() != CV_8U && m.depth() != CV_16U)
    throw IoError(cat("cannot read slice '", path, "': it is ", depth_name(m.depth()),
                      "; segment reads 8- or 16-bit greyscale slices (convert them, or give an HDF5 volume)"));
  return m;
}

cv::Mat imread_checked(const std::string& path) {
  try {
    return decode_slice(path, cv::imread(path, cv::IMREAD_UNCHANGED));
  } catch (const cv::Exception& e) {
    throw IoError(cat("cannot read slice '", path, "': ", e.err));
  }
}

void copy_into(const cv::Mat& m, Array3<std::uint16_t>& volume, std::size_t z) {
  cv::Mat dst(static_cast<int>(volume.ny()), static_cast<int>(volume.nx()), CV_16UC1, volume.slice(z));
  if (m.depth() == CV_16U)
    m.copyTo(dst);
  else
    m.convertTo(dst, CV_16U);  // 8-bit values kept as they are, 0..255
}

std::string size_mismatch(const std::string& what, const cv::Mat& m, const std::string& first_what,
                          const std::array<std::size_t, 3>& shape) {
  return cat(what, " is ", m.cols, " x ", m.rows, " voxels but ", first_what, " is ", shape[2], " x ", shape[1],
             " (width x height): all slices must have the same size");
}

// ------------------------------------------------------------------------------------ HDF5

struct DatasetType {
  H5T_class_t cls = H5T_NO_CLASS;
  std::size_t size = 0;
  bool is_signed = false;
};

DatasetType dataset_type(const h5::Group& root, const std::string& name) {
  h5::Id ds(H5Dopen2(root.id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) throw SchemaError(cat(root.where(name), ": not a dataset"));
  h5::Id type(H5Dget_type(ds.get()), H5Tclose);
  DatasetType t;
  t.cls = H5Tget_class(type.get());
  t.size = H5Tget_size(type.get());
  t.is_signed = t.cls == H5T_INTEGER && H5Tget_sign(type.get()) == H5T_SGN_2;
  return t;
}

struct VisitState {
  std::vector<std::string> found;
};

herr_t collect_3d(hid_t group, const char* name, void* data) {
  const hid_t obj = H5Oopen(group, name, H5P_DEFAULT);
  if (obj < 0) return 0;
  if (H5Iget_type(obj) == H5I_DATASET) {
    const hid_t space = H5Dget_space(obj);
    if (space >= 0) {
      if (H5Sget_simple_extent_ndims(space) == 3) static_cast<VisitState*>(data)->found.push_back(cat("/", name));
      H5Sclose(space);
    }
  }
  H5Oclose(obj);
  return 0;
}

#if H5_VERSION_GE(1, 12, 0)
herr_t visit_link(hid_t group, const char* name, const H5L_info2_t* info, void* data) {
  return info->type == H5L_TYPE_HARD ? collect_3d(group, name, data) : 0;
}
std::vector<std::string> datasets_3d(const h5::Group& root) {
  VisitState s;
  H5Lvisit2(root.id(), H5_INDEX_NAME, H5_ITER_INC, visit_link, &s);
  return s.found;
}
#else
herr_t visit_link(hid_t group, const char* name, const H5L_info_t* info, void* data) {
  return info->type == H5L_TYPE_HARD ? collect_3d(group, name, data) : 0;
}
std::vector<std::string> datasets_3d(const h5::Group& root) {
  VisitState s;
  H5Lvisit(root.id(), H5_INDEX_NAME, H5_ITER_INC, visit_link, &s);
  return s.found;
}
#endif

StackSource probe_hdf5(const std::string& path, const std::string& dataset) {
  h5::File f = h5::File::open(path);
  const h5::Group& root = f.root();
  if (root.has_attr("schema")) {
    const std::string schema = root.attr_string("schema");
    throw SchemaError(cat(path, ": holds '", schema,
                          "' (an idem output), not a CT volume; segment reads a folder of slices, a multi-page "
                          "TIFF or an HDF5 file with a 3D intensity dataset"));
  }
  StackSource s;
  s.kind = StackKind::kHdf5;
  s.path = path;
  std::string name = dataset;
  if (name.empty()) {
    if (root.has("image") && root.shape("image").size() == 3) {
      name = "/image";
    } else {
      const auto found = datasets_3d(root);
      if (found.empty())
        throw SchemaError(cat(path, ": no 3D dataset in the file; segment needs a [z][y][x] intensity volume"));
      if (found.size() > 1)
        throw SchemaError(cat(path, ": holds several 3D datasets (", join(found),
                              "); choose one with --set segment.dataset=NAME"));
      name = found[0];
    }
  }
  if (name.front() != '/') name = "/" + name;
  const std::string rel = name.substr(1);
  if (!root.has(rel)) {
    const auto found = datasets_3d(root);
    throw SchemaError(cat(path, ": no dataset '", name, "'",
                          found.empty() ? std::string("; the file holds no 3D dataset")
                                        : cat("; its 3D datasets: ", join(found))));
  }
  const auto shape = root.shape(rel);
  if (shape.size() != 3)
    throw SchemaError(cat(root.where(rel), ": has ", shape.size(), " dimensions; a 3D [z][y][x] volume is expected"));
  const DatasetType t = dataset_type(root, rel);
  if (t.cls != H5T_INTEGER && t.cls != H5T_FLOAT)
    throw SchemaError(cat(root.where(rel), ": holds non-numeric data; a volume of intensities is expected"));
  s.dataset = name;
  s.shape = {static_cast<std::size_t>(shape[0]), static_cast<std::size_t>(shape[1]),
             static_cast<std::size_t>(shape[2])};
  s.bits = static_cast<int>(8 * t.size);
  s.rescaled = !(t.cls == H5T_INTEGER && !t.is_signed && t.size <= 2);
  for (const std::string& object : {rel, std::string()}) {
    if (!root.has_attr("voxel_size", object)) continue;
    const auto v = root.attr_doubles("voxel_size", object);
    const bool cubic = v.size() == 1 || (v.size() == 3 && v[0] == v[1] && v[1] == v[2]);
    if (v.empty() || !cubic)
      throw SchemaError(cat(root.where(object), ": voxel_size attribute has ", v.size(),
                            " unequal values; segment needs cubic voxels (one voxel_size)"));
    if (!(v[0] > 0) || !std::isfinite(v[0]))
      throw SchemaError(cat(root.where(object), ": voxel_size attribute is ", v[0], "; it must be > 0 (metres)"));
    s.voxel_size = v[0];
    break;
  }
  return s;
}

// Reads [z0, z0 + n) of the dataset, converted by HDF5 to `type`, into `out`.
void read_slab(hid_t ds, std::size_t z0, std::size_t n, const std::array<std::size_t, 3>& shape, hid_t type,
               void* out, const std::string& where) {
  h5::Id fspace(H5Dget_space(ds), H5Sclose);
  const hsize_t start[3] = {z0, 0, 0};
  const hsize_t count[3] = {n, shape[1], shape[2]};
  H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
  h5::Id mspace(H5Screate_simple(3, count, nullptr), H5Sclose);
  if (H5Dread(ds, type, mspace.get(), fspace.get(), H5P_DEFAULT, out) < 0)
    throw IoError(cat("cannot read ", where, " (slices ", z0, "..", z0 + n - 1,
                      "): corrupt file or values out of range"));
}

CtImage read_hdf5(const StackSource& s) {
  h5::File f = h5::File::open(s.path);
  const std::string rel = s.dataset.substr(1);
  const std::string where = f.root().where(rel);
  h5::Id ds(H5Dopen2(f.root().id(), rel.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) throw SchemaError(cat(where, ": not a dataset"));
  CtImage out;
  out.image = Array3<std::uint16_t>(s.shape[0], s.shape[1], s.shape[2]);
  const std::size_t plane = s.shape[1] * s.shape[2];
  // Slabs of about 4 Mi voxels bound the conversion buffer and let Ctrl-C through.
  const std::size_t slab = std::max<std::size_t>(1, (std::size_t(1) << 22) / std::max<std::size_t>(plane, 1));
  Progress progress("read", static_cast<std::int64_t>(s.shape[0]), "slices");
  if (!s.rescaled) {
    for (std::size_t z = 0; z < s.shape[0]; z += slab) {
      const std::size_t n = std::min(slab, s.shape[0] - z);
      read_slab(ds.get(), z, n, s.shape, H5T_NATIVE_UINT16, out.image.slice(z), where);
      progress.advance(static_cast<std::int64_t>(n));
    }
    return out;
  }
  // Other types: two passes, the range first, then the linear map onto 0..65535.
  std::vector<double> buf(slab * plane);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t z = 0; z < s.shape[0]; z += slab) {
    const std::size_t n = std::min(slab, s.shape[0] - z);
    read_slab(ds.get(), z, n, s.shape, H5T_NATIVE_DOUBLE, buf.data(), where);
    for (std::size_t i = 0; i < n * plane; ++i) {
      if (!std::isfinite(buf[i]))
        throw SchemaError(cat(where, ": holds a non-finite value (", buf[i], ") at slice ", z + i / plane));
      lo = std::min(lo, buf[i]);
      hi = std::max(hi, buf[i]);
    }
  }
  out.offset = lo;
  out.scale = hi > lo ? (hi - lo) / 65535.0 : 1.0;
  for (std::size_t z = 0; z < s.shape[0]; z += slab) {
    const std::size_t n = std::min(slab, s.shape[0] - z);
    read_slab(ds.get(), z, n, s.shape, H5T_NATIVE_DOUBLE, buf.data(), where);
    std::uint16_t* dst = out.image.slice(z);
    for (std::size_t i = 0; i < n * plane; ++i)
      dst[i] = static_cast<std::uint16_t>(std::clamp(std::round((buf[i] - lo) / out.scale), 0.0, 65535.0));
    progress.advance(static_cast<std::int64_t>(n));
  }
  return out;
}

}  // namespace

StackSource probe_stack(const std::string& path, const std::string& dataset) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError(cat("cannot open '", path, "': no such file or folder"));
  if (fs::is_directory(path, ec)) {
    StackSource s;
    s.kind = StackKind::kSliceFolder;
    s.path = path;
    std::size_t others = 0;
    for (const auto& e : fs::directory_iterator(path, ec)) {
      const std::string name = e.path().filename().string();
      if (name.empty() || name[0] == '.') continue;  // hidden files (.DS_Store, editors' backups)
      if (!e.is_regular_file(ec) && !e.is_symlink(ec)) continue;
      if (has_image_extension(e.path()))
        s.slices.push_back(e.path().string());
      else
        ++others;
    }
    if (ec) throw IoError(cat("cannot list folder '", path, "': ", ec.message()));
    if (s.slices.empty())
      throw IoError(cat("folder '", path, "' holds no slices (.tif, .tiff or .png files)",
                        others ? cat("; its ", others, " other file", others == 1 ? " is" : "s are", " ignored")
                               : std::string(": it is empty")));
    std::sort(s.slices.begin(), s.slices.end(), [](const std::string& a, const std::string& b) {
      return natural_less(fs::path(a).filename().string(), fs::path(b).filename().string());
    });
    const cv::Mat first = imread_checked(s.slices.front());
    s.shape = {s.slices.size(), static_cast<std::size_t>(first.rows), static_cast<std::size_t>(first.cols)};
    s.bits = first.depth() == CV_16U ? 16 : 8;
    return s;
  }
  if (H5Fis_hdf5(path.c_str()) > 0) return probe_hdf5(path, dataset);
  std::string ext = fs::path(path).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".h5" || ext == ".hdf5" || ext == ".hdf" || ext == ".he5")
    throw IoError(cat("cannot open '", path, "': not an HDF5 file"));
  if (!cv::haveImageReader(path))
    throw IoError(cat("cannot read '", path,
                      "': not a TIFF, PNG or HDF5 file; segment reads a folder of slices, a multi-page TIFF "
                      "or an HDF5 volume"));
  StackSource s;
  s.kind = StackKind::kImageFile;
  s.path = path;
  std::size_t pages = 0;
  try {
    pages = cv::imcount(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw IoError(cat("cannot read '", path, "': ", e.err));
  }
  if (pages == 0) throw IoError(cat("cannot read '", path, "': no image pages in the file"));
  const cv::Mat first = imread_checked(path);
  s.shape = {pages, static_cast<std::size_t>(first.rows), static_cast<std::size_t>(first.cols)};
  s.bits = first.depth() == CV_16U ? 16 : 8;
  s.read_overhead_per_voxel = s.bits / 8.0;  // the decoded pages are held until copied
  return s;
}

CtImage read_stack(const StackSource& s) {
  if (s.kind == StackKind::kHdf5) return read_hdf5(s);
  CtImage out;
  out.image = Array3<std::uint16_t>(s.shape[0], s.shape[1], s.shape[2]);
  if (s.kind == StackKind::kImageFile) {
    std::vector<cv::Mat> pages;
    try {
      if (!cv::imreadmulti(s.path, pages, cv::IMREAD_UNCHANGED) || pages.empty())
        throw IoError(cat("cannot read '", s.path, "': the pages cannot be decoded (damaged file?)"));
    } catch (const cv::Exception& e) {
      throw IoError(cat("cannot read '", s.path, "': ", e.err));
    }
    if (pages.size() != s.shape[0])
      throw IoError(cat("cannot read '", s.path, "': ", pages.size(), " pages decoded of ", s.shape[0]));
    for (std::size_t z = 0; z < pages.size(); ++z) {
      const std::string what = cat("page ", z + 1, " of '", s.path, "'");
      const cv::Mat m = decode_slice(what, pages[z]);
      if (static_cast<std::size_t>(m.rows) != s.shape[1] || static_cast<std::size_t>(m.cols) != s.shape[2])
        throw IoError(size_mismatch(what, m, "page 1", s.shape));
      if ((m.depth() == CV_16U ? 16 : 8) != s.bits)
        throw IoError(cat(what, " is ", depth_name(m.depth()), " but page 1 is ", s.bits, "-bit"));
      copy_into(m, out.image, z);
      pages[z].release();
    }
    return out;
  }
  // A folder: slices decode in parallel; the first problem in slice order is reported, so the
  // message does not depend on the thread count.
  std::vector<std::string> problems(s.shape[0]);
  Progress progress("read", static_cast<std::int64_t>(s.shape[0]), "slices");
  const std::string first = fs::path(s.slices.front()).filename().string();
  tbb::parallel_for(std::size_t(0), s.shape[0], [&](std::size_t z) {
    try {
      const cv::Mat m = imread_checked(s.slices[z]);
      if (static_cast<std::size_t>(m.rows) != s.shape[1] || static_cast<std::size_t>(m.cols) != s.shape[2]) {
        problems[z] = size_mismatch(cat("slice '", s.slices[z], "'"), m, cat("'", first, "'"), s.shape);
      } else if ((m.depth() == CV_16U ? 16 : 8) != s.bits) {
        problems[z] = cat("slice '", s.slices[z], "' is ", depth_name(m.depth()), " but '", first, "' is ", s.bits,
                          "-bit: all slices must have the same bit depth");
      } else {
        copy_into(m, out.image, z);
      }
    } catch (const IoError& e) {
      problems[z] = e.what();
    }
    progress.advance();
  });
  for (const auto& p : problems)
    if (!p.empty()) throw IoError(p);
  return out;
}

}  // namespace idem::image
