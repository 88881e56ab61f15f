#include "idem/io/h5.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"

namespace idem::h5 {

namespace fs = std::filesystem;

namespace {
// HDF5 prints its error stack by default; idem reports errors itself.
struct Silencer {
  Silencer() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
} g_silencer;

std::string shape_text(const std::vector<hsize_t>& s) {
  std::string t = "[";
  for (size_t i = 0; i < s.size(); ++i) t += (i ? " x " : "") + std::to_string(s[i]);
  return t + "]";
}

Id vlen_string_type() {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return Id(t, H5Tclose);
}

// The strings of `p` as HDF5 read them (variable-length, `type` over `space`), copied out, and
// HDF5's buffers freed.
std::vector<std::string> take_strings(std::vector<char*>& p, hid_t type, hid_t space) {
  std::vector<std::string> out;
  out.reserve(p.size());
  for (char* c : p) out.emplace_back(c ? c : "");
  if (!p.empty()) H5Dvlen_reclaim(type, space, H5P_DEFAULT, p.data());
  return out;
}

// Chunk shape of about 256 KiB for a dataset of `shape` with elements of `bytes` bytes.
std::vector<hsize_t> auto_chunk(const std::vector<hsize_t>& shape, size_t bytes) {
  std::vector<hsize_t> c = shape;
  for (auto& d : c) d = std::max<hsize_t>(d, 1);
  auto total = [&] {
    hsize_t n = bytes;
    for (auto d : c) n *= d;
    return n;
  };
  while (total() > 256 * 1024) {
    auto it = std::max_element(c.begin(), c.end());
    if (*it <= 1) break;
    *it = (*it + 1) / 2;
  }
  return c;
}
}  // namespace

template <> hid_t native_type<double>() { return H5T_NATIVE_DOUBLE; }
template <> hid_t native_type<float>() { return H5T_NATIVE_FLOAT; }
template <> hid_t native_type<std::int8_t>() { return H5T_NATIVE_INT8; }
template <> hid_t native_type<std::uint8_t>() { return H5T_NATIVE_UINT8; }
template <> hid_t native_type<std::int16_t>() { return H5T_NATIVE_INT16; }
template <> hid_t native_type<std::uint16_t>() { return H5T_NATIVE_UINT16; }
template <> hid_t native_type<std::int32_t>() { return H5T_NATIVE_INT32; }
template <> hid_t native_type<std::uint32_t>() { return H5T_NATIVE_UINT32; }
template <> hid_t native_type<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> hid_t native_type<std::uint64_t>() { return H5T_NATIVE_UINT64; }

void Id::reset() {
  if (id_ >= 0 && closer_) closer_(id_);
  id_ = H5I_INVALID_HID;
}

// -------------------------------------------------------------------------------------- Group

std::string Group::where(const std::string& name) const {
  std::string p = path_;
  if (!name.empty()) p = (p == "/" ? "/" : p + "/") + name;
  return cat(file_, ":", p);
}

bool Group::has(const std::string& name) const {
  // Check each component so that a missing intermediate group is not an error.
  std::string prefix;
  for (const auto& part : split(name, '/')) {
    if (part.empty()) continue;
    prefix += (prefix.empty() ? "" : "/") + part;
    if (H5Lexists(id(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

Group Group::create_group(const std::string& name) const {
  Id gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
  H5Pset_obj_track_times(gcpl.get(), false);
  hid_t g = H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT);
  if (g < 0) throw IoError(cat("cannot create group ", where(name)));
  return Group(Id(g, H5Gclose), file_, (path_ == "/" ? "/" : path_ + "/") + name);
}

Group Group::group(const std::string& name) const {
  if (!has(name)) throw SchemaError(cat(where(name), ": missing group"));
  hid_t g = H5Gopen2(id(), name.c_str(), H5P_DEFAULT);
  if (g < 0) throw SchemaError(cat(where(name), ": not a group"));
  return Group(Id(g, H5Gclose), file_, (path_ == "/" ? "/" : path_ + "/") + name);
}

Group Group::require_group(const std::string& path) const {
  Group g = *this;
  for (const auto& part : split(path, '/')) {
    if (part.empty()) continue;
    g = g.has(part) ? g.group(part) : g.create_group(part);
  }
  return g;
}

std::vector<hsize_t> Group::shape(const std::string& name) const {
  if (!has(name)) throw SchemaError(cat(where(name), ": missing dataset"));
  Id ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) throw SchemaError(cat(where(name), ": not a dataset"));
  Id space(H5Dget_space(ds.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(std::max(rank, 0));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

void Group::rank_mismatch(const std::string& name, const std::vector<hsize_t>& s, int rank) const {
  throw SchemaError(cat(where(name), ": has shape ", shape_text(s), ", expected ", rank, " dimensions"));
}

void Group::width_mismatch(const std::string& name, const std::vector<hsize_t>& s, size_t width) const {
  throw SchemaError(cat(where(name), ": has shape ", shape_text(s), ", expected [n x ", width, "]"));
}

void Group::write_raw(const std::string& name, hid_t type, const void* data,
                      const std::vector<hsize_t>& shape, const DatasetOptions& options) const {
  Id space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr), H5Sclose);
  Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_obj_track_times(dcpl.get(), false);
  hsize_t n = 1;
  for (auto d : shape) n *= d;
  if ((options.compression > 0 || !options.chunk.empty()) && n > 0) {
    std::vector<hsize_t> chunk = options.chunk.empty() ? auto_chunk(shape, H5Tget_size(type)) : options.chunk;
    H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
    if (options.compression > 0) {
      H5Pset_shuffle(dcpl.get());
      H5Pset_deflate(dcpl.get(), static_cast<unsigned>(options.compression));
    }
  }
  Id lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Id ds(H5Dcreate2(id(), name.c_str(), type, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) throw IoError(cat("cannot create dataset ", where(name)));
  if (n > 0 && H5Dwrite(ds.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw IoError(cat("cannot write dataset ", where(name), " (disk full?)"));
  if (!options.unit.empty()) set_attr("unit", options.unit, name);
}

Appendable Group::create_appendable_raw(const std::string& name, hid_t type, const std::vector<hsize_t>& inner,
                                        const DatasetOptions& options, hsize_t chunk_rows) const {
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{std::max<hsize_t>(chunk_rows, 1)};
  for (auto d : inner) {
    dims.push_back(d);
    maxdims.push_back(d);
    chunk.push_back(std::max<hsize_t>(d, 1));
  }
  Id space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()), H5Sclose);
  Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_obj_track_times(dcpl.get(), false);
  H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
  if (options.compression > 0) {
    H5Pset_shuffle(dcpl.get());
    H5Pset_deflate(dcpl.get(), static_cast<unsigned>(options.compression));
  }
  Id lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  hid_t ds = H5Dcreate2(id(), name.c_str(), type, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT);
  if (ds < 0) throw IoError(cat("cannot create dataset ", where(name)));
  Appendable a;
  a.id_ = std::make_shared<Id>(ds, H5Dclose);
  a.inner_ = inner;
  a.where_ = where(name);
  if (!options.unit.empty()) set_attr("unit", options.unit, name);
  return a;
}

void Appendable::append_raw(hid_t type, const void* data, hsize_t count) {
  if (!valid()) throw IoError("internal: append to a closed dataset");
  if (count == 0) return;
  std::vector<hsize_t> dims{rows_ + count}, start{rows_}, block{count};
  for (auto d : inner_) {
    dims.push_back(d);
    start.push_back(0);
    block.push_back(d);
  }
  if (H5Dset_extent(id_->get(), dims.data()) < 0) throw IoError(cat("cannot extend ", where_));
  Id fspace(H5Dget_space(id_->get()), H5Sclose);
  H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, block.data(), nullptr);
  Id mspace(H5Screate_simple(static_cast<int>(block.size()), block.data(), nullptr), H5Sclose);
  if (H5Dwrite(id_->get(), type, mspace.get(), fspace.get(), H5P_DEFAULT, data) < 0)
    throw IoError(cat("cannot write to ", where_, " (disk full?)"));
  rows_ += count;
}

void Group::write_strings(const std::string& name, const std::vector<std::string>& values) const {
  std::vector<const char*> p;
  p.reserve(values.size());
  for (const auto& v : values) p.push_back(v.c_str());
  Id type = vlen_string_type();
  write_raw(name, type.get(), p.data(), {p.size()}, {});
}

std::vector<std::string> Group::read_strings(const std::string& name) const {
  Id ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) throw SchemaError(cat(where(name), ": missing dataset"));
  Id ftype(H5Dget_type(ds.get()), H5Tclose);
  if (H5Tget_class(ftype.get()) != H5T_STRING || !H5Tis_variable_str(ftype.get()))
    throw SchemaError(cat(where(name), ": expected variable-length strings"));
  const std::vector<hsize_t> s = shape(name);
  if (s.size() != 1) rank_mismatch(name, s, 1);
  std::vector<char*> p(s[0], nullptr);
  Id type = vlen_string_type();
  if (!p.empty() && H5Dread(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()) < 0)
    throw IoError(cat("cannot read dataset ", where(name)));
  Id space(H5Dget_space(ds.get()), H5Sclose);
  return take_strings(p, type.get(), space.get());
}

void Group::read_raw(const std::string& name, hid_t type, void* data) const {
  Id ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) throw SchemaError(cat(where(name), ": missing dataset"));
  Id ftype(H5Dget_type(ds.get()), H5Tclose);
  const H5T_class_t fc = H5Tget_class(ftype.get());
  const H5T_class_t mc = H5Tget_class(type);
  if (fc != H5T_INTEGER && fc != H5T_FLOAT)
    throw SchemaError(cat(where(name), ": holds non-numeric data"));
  if (mc == H5T_INTEGER && fc == H5T_FLOAT)
    throw SchemaError(cat(where(name), ": holds real numbers where integers are expected"));
  if (H5Dread(ds.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw IoError(cat("cannot read dataset ", where(name), " (corrupt file or values out of range)"));
}

Id Group::open_object(const std::string& object) const {
  if (object.empty()) {
    hid_t o = H5Oopen(id(), ".", H5P_DEFAULT);
    return Id(o, H5Oclose);
  }
  if (!has(object)) throw SchemaError(cat(where(object), ": missing object"));
  hid_t o = H5Oopen(id(), object.c_str(), H5P_DEFAULT);
  if (o < 0) throw SchemaError(cat(where(object), ": cannot open"));
  return Id(o, H5Oclose);
}

namespace {
void replace_attr(hid_t obj, const std::string& name) {
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
}
}  // namespace

void Group::set_attr(const std::string& name, const std::string& value, const std::string& object) const {
  Id obj = open_object(object);
  replace_attr(obj.get(), name);
  Id type = vlen_string_type();
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  Id a(H5Acreate2(obj.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  const char* p = value.c_str();
  if (!a.valid() || H5Awrite(a.get(), type.get(), &p) < 0)
    throw IoError(cat("cannot write attribute '", name, "' on ", where(object)));
}

void Group::set_attr(const std::string& name, double value, const std::string& object) const {
  Id obj = open_object(object);
  replace_attr(obj.get(), name);
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  Id a(H5Acreate2(obj.get(), name.c_str(), H5T_NATIVE_DOUBLE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), H5T_NATIVE_DOUBLE, &value) < 0)
    throw IoError(cat("cannot write attribute '", name, "' on ", where(object)));
}

void Group::set_attr(const std::string& name, long value, const std::string& object) const {
  Id obj = open_object(object);
  replace_attr(obj.get(), name);
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  std::int64_t v = value;
  Id a(H5Acreate2(obj.get(), name.c_str(), H5T_NATIVE_INT64, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), H5T_NATIVE_INT64, &v) < 0)
    throw IoError(cat("cannot write attribute '", name, "' on ", where(object)));
}

void Group::set_attr(const std::string& name, const std::vector<double>& value, const std::string& object) const {
  Id obj = open_object(object);
  replace_attr(obj.get(), name);
  hsize_t n = value.size();
  Id space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  Id a(H5Acreate2(obj.get(), name.c_str(), H5T_NATIVE_DOUBLE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), H5T_NATIVE_DOUBLE, value.data()) < 0)
    throw IoError(cat("cannot write attribute '", name, "' on ", where(object)));
}

void Group::set_attr(const std::string& name, const std::vector<long>& value, const std::string& object) const {
  Id obj = open_object(object);
  replace_attr(obj.get(), name);
  std::vector<std::int64_t> v(value.begin(), value.end());
  hsize_t n = v.size();
  Id space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  Id a(H5Acreate2(obj.get(), name.c_str(), H5T_NATIVE_INT64, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), H5T_NATIVE_INT64, v.data()) < 0)
    throw IoError(cat("cannot write attribute '", name, "' on ", where(object)));
}

void Group::set_attr(const std::string& name, const std::vector<std::string>& value, const std::string& object) const {
  Id obj = open_object(object);
  replace_attr(obj.get(), name);
  std::vector<const char*> p;
  for (const auto& s : value) p.push_back(s.c_str());
  hsize_t n = p.size();
  Id type = vlen_string_type();
  Id space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  Id a(H5Acreate2(obj.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), type.get(), p.data()) < 0)
    throw IoError(cat("cannot write attribute '", name, "' on ", where(object)));
}

bool Group::has_attr(const std::string& name, const std::string& object) const {
  if (!object.empty() && !has(object)) return false;
  Id obj = open_object(object);
  return H5Aexists(obj.get(), name.c_str()) > 0;
}

std::string Group::attr_string(const std::string& name, const std::string& object) const {
  Id obj = open_object(object);
  if (H5Aexists(obj.get(), name.c_str()) <= 0)
    throw SchemaError(cat(where(object), ": missing attribute '", name, "'"));
  Id a(H5Aopen(obj.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
  Id ftype(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(ftype.get()) != H5T_STRING)
    throw SchemaError(cat(where(object), ": attribute '", name, "' is not text"));
  if (H5Tis_variable_str(ftype.get()) > 0) {
    Id type = vlen_string_type();
    char* p = nullptr;
    if (H5Aread(a.get(), type.get(), &p) < 0)
      throw IoError(cat("cannot read attribute '", name, "' on ", where(object)));
    std::string s = p ? p : "";
    Id space(H5Aget_space(a.get()), H5Sclose);
    H5Dvlen_reclaim(type.get(), space.get(), H5P_DEFAULT, &p);
    return s;
  }
  const size_t size = H5Tget_size(ftype.get());
  std::string s(size, '\0');
  Id type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), size);
  if (H5Aread(a.get(), type.get(), s.data()) < 0)
    throw IoError(cat("cannot read attribute '", name, "' on ", where(object)));
  s.resize(std::strlen(s.c_str()));
  return s;
}

std::vector<std::string> Group::attr_strings(const std::string& name, const std::string& object) const {
  Id obj = open_object(object);
  if (H5Aexists(obj.get(), name.c_str()) <= 0)
    throw SchemaError(cat(where(object), ": missing attribute '", name, "'"));
  Id a(H5Aopen(obj.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
  Id ftype(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(ftype.get()) != H5T_STRING || H5Tis_variable_str(ftype.get()) <= 0)
    throw SchemaError(cat(where(object), ": attribute '", name, "' is not a list of variable-length strings"));
  Id space(H5Aget_space(a.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  std::vector<char*> p(n > 0 ? static_cast<size_t>(n) : 0, nullptr);
  Id type = vlen_string_type();
  if (!p.empty() && H5Aread(a.get(), type.get(), p.data()) < 0)
    throw IoError(cat("cannot read attribute '", name, "' on ", where(object)));
  return take_strings(p, type.get(), space.get());
}

std::vector<double> Group::attr_doubles(const std::string& name, const std::string& object) const {
  Id obj = open_object(object);
  if (H5Aexists(obj.get(), name.c_str()) <= 0)
    throw SchemaError(cat(where(object), ": missing attribute '", name, "'"));
  Id a(H5Aopen(obj.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
  Id ftype(H5Aget_type(a.get()), H5Tclose);
  const auto c = H5Tget_class(ftype.get());
  if (c != H5T_FLOAT && c != H5T_INTEGER)
    throw SchemaError(cat(where(object), ": attribute '", name, "' is not numeric"));
  Id space(H5Aget_space(a.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  std::vector<double> v(static_cast<size_t>(std::max<hssize_t>(n, 0)));
  if (!v.empty() && H5Aread(a.get(), H5T_NATIVE_DOUBLE, v.data()) < 0)
    throw IoError(cat("cannot read attribute '", name, "' on ", where(object)));
  return v;
}

double Group::attr_double(const std::string& name, const std::string& object) const {
  const auto v = attr_doubles(name, object);
  if (v.size() != 1)
    throw SchemaError(cat(where(object), ": attribute '", name, "' has ", v.size(), " values, expected 1"));
  return v[0];
}

// --------------------------------------------------------------------------------------- File

File::File(File&&) noexcept = default;
File& File::operator=(File&&) noexcept = default;

File::~File() {
  root_ = Group();  // closes the file (the last reference) before the temporary is removed
}

File File::create(const std::string& path) {
  File f;
  f.path_ = path;
  f.output_ = std::make_unique<io::AtomicOutput>(path);
  Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  // Close everything when the file closes, so commit() can rename it safely.
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  hid_t id = H5Fcreate(f.output_->temp_path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
  if (id < 0) throw IoError(cat("cannot create '", path, "' (folder not writable?)"));
  f.root_ = Group(Id(id, H5Fclose), path, "/");
  return f;
}

File File::open(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError(cat("cannot open '", path, "': no such file"));
  if (fs::is_directory(path, ec)) throw IoError(cat("cannot open '", path, "': it is a folder, not an HDF5 file"));
  if (H5Fis_hdf5(path.c_str()) <= 0) throw IoError(cat("cannot open '", path, "': not an HDF5 file"));
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw IoError(cat("cannot open '", path, "': unreadable or corrupt HDF5 file"));
  File f;
  f.path_ = path;
  f.root_ = Group(Id(id, H5Fclose), path, "/");
  return f;
}

File File::open(const std::string& path, const std::string& schema, int major) {
  File f = open(path);
  if (!f.root_.has_attr("schema"))
    throw SchemaError(cat(path, ": not an idem file (no 'schema' attribute); expected ", schema));
  const std::string got = f.root_.attr_string("schema");
  if (got != schema)
    throw SchemaError(cat(path, ": holds '", got, "' but '", schema, "' is expected"));
  const std::string version = f.root_.has_attr("schema_version") ? f.root_.attr_string("schema_version") : "";
  const int got_major = std::atoi(version.c_str());
  if (version.empty() || got_major != major)
    throw SchemaError(cat(path, ": ", schema, " version '", version, "' is not supported (this reader takes ",
                          major, ".x)"));
  return f;
}

void File::write_info(const FileInfo& info) {
  root_.set_attr("schema", info.schema);
  root_.set_attr("schema_version", info.schema_version);
  root_.set_attr("creator", info.creator);
  root_.set_attr("config", info.config);
  root_.set_attr("inputs", info.inputs);
}

FileInfo File::read_info() const {
  FileInfo i;
  auto get = [&](const char* n) { return root_.has_attr(n) ? root_.attr_string(n) : std::string(); };
  i.schema = get("schema");
  i.schema_version = get("schema_version");
  i.creator = get("creator");
  i.config = get("config");
  i.inputs = get("inputs");
  return i;
}

void File::commit() {
  if (!output_) throw IoError(cat("'", path_, "' was opened for reading; nothing to commit"));
  if (H5Fflush(root_.id(), H5F_SCOPE_GLOBAL) < 0) throw IoError(cat("cannot flush '", path_, "'"));
  root_ = Group();
  output_->commit();
}

std::string file_schema(const std::string& path) {
  File f = File::open(path);
  return f.root().has_attr("schema") ? f.root().attr_string("schema") : std::string();
}

}  // namespace idem::h5
