// A thin RAII layer over the HDF5 C API, with idem's file conventions (docs/file-formats.md):
// root attributes (schema, schema_version, creator, config, inputs), a `unit` attribute on every
// dataset with a unit, schema checks on read, chunked and compressed large datasets, and
// atomic creation (a file is written under a temporary name and renamed by commit()).
// Files are byte-for-byte reproducible: object modification times are not recorded.
// HDF5's own error printing is silenced; failures become IoError / SchemaError with the
// file and object named.
#pragma once

#include <hdf5.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "idem/io/atomic_output.hpp"

namespace idem::h5 {

// An owned hid_t, closed with the right H5*close on destruction.
class Id {
 public:
  using Closer = herr_t (*)(hid_t);
  Id() = default;
  Id(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~Id() { reset(); }
  Id(Id&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = H5I_INVALID_HID; }
  Id& operator=(Id&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      closer_ = o.closer_;
      o.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset();

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

// The native HDF5 type of T.
template <class T>
hid_t native_type();

// Options for a new dataset.
struct DatasetOptions {
  std::string unit;       // SI unit; written as the `unit` attribute when non-empty
  int compression = 0;    // deflate level 0-9 (0: none); implies chunking
  std::vector<hsize_t> chunk;  // chunk shape; empty: chosen automatically when compressing
};

class Group;

// A dataset that grows along its first dimension (frames of a run), chunked along it.
class Appendable {
 public:
  Appendable() = default;
  // Rows appended so far.
  hsize_t rows() const { return rows_; }
  // Appends `count` rows of the inner shape from `data` (row-major, native type T).
  template <class T>
  void append(const T* data, hsize_t count = 1) {
    append_raw(native_type<T>(), data, count);
  }
  bool valid() const { return id_ && id_->valid(); }

 private:
  friend class Group;
  void append_raw(hid_t type, const void* data, hsize_t count);
  std::shared_ptr<Id> id_;
  std::vector<hsize_t> inner_;
  hsize_t rows_ = 0;
  std::string where_;
};

class Group {
 public:
  Group() = default;
  Group(Id id, std::string file, std::string path)
      : id_(std::make_shared<Id>(std::move(id))), file_(std::move(file)), path_(std::move(path)) {}
  hid_t id() const { return id_->get(); }
  const std::string& path() const { return path_; }
  const std::string& file_name() const { return file_; }
  // "file.h5:/grains/volume" for messages.
  std::string where(const std::string& name = "") const;

  bool has(const std::string& name) const;
  Group create_group(const std::string& name) const;
  // Opens an existing group; SchemaError if it is missing.
  Group group(const std::string& name) const;
  // Opens or creates a chain of groups ("particles/grains/position").
  Group require_group(const std::string& path) const;

  // Dataset shape; SchemaError if missing.
  std::vector<hsize_t> shape(const std::string& name) const;

  template <class T>
  void write(const std::string& name, const T* data, const std::vector<hsize_t>& shape,
             const DatasetOptions& options = {}) const {
    write_raw(name, native_type<T>(), data, shape, options);
  }
  template <class T>
  void write(const std::string& name, const std::vector<T>& data, const DatasetOptions& options = {}) const {
    write_raw(name, native_type<T>(), data.data(), {data.size()}, options);
  }
  template <class T, size_t N>
  void write(const std::string& name, const std::vector<std::array<T, N>>& rows,
             const DatasetOptions& options = {}) const {
    write_raw(name, native_type<T>(), rows.empty() ? nullptr : rows[0].data(), {rows.size(), N}, options);
  }

  // A dataset of shape [0][inner...] that grows by appending rows; `chunk_rows` rows per chunk.
  template <class T>
  Appendable create_appendable(const std::string& name, const std::vector<hsize_t>& inner,
                               const DatasetOptions& options = {}, hsize_t chunk_rows = 64) const {
    return create_appendable_raw(name, native_type<T>(), inner, options, chunk_rows);
  }

  // Reads a whole dataset, converting to T. SchemaError if missing or if `rank` (when >= 0)
  // or the trailing `width` (when > 0) do not match.
  // A 1-D dataset of variable-length UTF-8 strings, and reading one back.
  void write_strings(const std::string& name, const std::vector<std::string>& values) const;
  std::vector<std::string> read_strings(const std::string& name) const;

  template <class T>
  std::vector<T> read(const std::string& name, std::vector<hsize_t>* shape_out = nullptr,
                      int rank = -1) const {
    std::vector<hsize_t> s = shape(name);
    if (rank >= 0 && static_cast<int>(s.size()) != rank) rank_mismatch(name, s, rank);
    size_t n = 1;
    for (auto d : s) n *= d;
    std::vector<T> out(n);
    read_raw(name, native_type<T>(), out.data());
    if (shape_out) *shape_out = s;
    return out;
  }
  template <class T, size_t N>
  std::vector<std::array<T, N>> read_rows(const std::string& name) const {
    std::vector<hsize_t> s = shape(name);
    if (s.size() != 2 || s[1] != N) width_mismatch(name, s, N);
    std::vector<std::array<T, N>> out(s[0]);
    if (!out.empty()) read_raw(name, native_type<T>(), out[0].data());
    return out;
  }

  // Attributes on this group, or on a dataset `object` inside it.
  void set_attr(const std::string& name, const std::string& value, const std::string& object = "") const;
  void set_attr(const std::string& name, const char* value, const std::string& object = "") const {
    set_attr(name, std::string(value), object);
  }
  void set_attr(const std::string& name, double value, const std::string& object = "") const;
  void set_attr(const std::string& name, long value, const std::string& object = "") const;
  void set_attr(const std::string& name, int value, const std::string& object = "") const {
    set_attr(name, static_cast<long>(value), object);
  }
  void set_attr(const std::string& name, const std::vector<double>& value, const std::string& object = "") const;
  void set_attr(const std::string& name, const std::vector<long>& value, const std::string& object = "") const;
  void set_attr(const std::string& name, const std::vector<std::string>& value, const std::string& object = "") const;
  bool has_attr(const std::string& name, const std::string& object = "") const;
  std::string attr_string(const std::string& name, const std::string& object = "") const;
  // A list of variable-length strings (as set_attr writes one); SchemaError if it is not one.
  std::vector<std::string> attr_strings(const std::string& name, const std::string& object = "") const;
  double attr_double(const std::string& name, const std::string& object = "") const;
  std::vector<double> attr_doubles(const std::string& name, const std::string& object = "") const;

 private:
  void write_raw(const std::string& name, hid_t type, const void* data, const std::vector<hsize_t>& shape,
                 const DatasetOptions& options) const;
  Appendable create_appendable_raw(const std::string& name, hid_t type, const std::vector<hsize_t>& inner,
                                   const DatasetOptions& options, hsize_t chunk_rows) const;
  void read_raw(const std::string& name, hid_t type, void* data) const;
  Id open_object(const std::string& object) const;
  [[noreturn]] void rank_mismatch(const std::string& name, const std::vector<hsize_t>& s, int rank) const;
  [[noreturn]] void width_mismatch(const std::string& name, const std::vector<hsize_t>& s, size_t width) const;

  std::shared_ptr<Id> id_;
  std::string file_;
  std::string path_;
};

// The root attributes every idem file carries.
struct FileInfo {
  std::string schema;          // "idem/labels"
  std::string schema_version;  // "1.0"
  std::string creator;         // "segment 0.1.0 (git abc)"
  std::string config;          // the resolved YAML
  std::string inputs;          // input files, one per line
};

class File {
 public:
  // Creates `path` for writing, under a temporary name until commit().
  static File create(const std::string& path);
  // Opens an existing file read-only. IoError if missing or not HDF5.
  static File open(const std::string& path);
  // Opens and checks the root `schema` is `schema` with major version `major`.
  // SchemaError otherwise, naming the file, what it holds and what was expected.
  static File open(const std::string& path, const std::string& schema, int major);

  File(File&&) noexcept;
  File& operator=(File&&) noexcept;
  ~File();

  Group& root() { return root_; }
  const Group& root() const { return root_; }
  const std::string& path() const { return path_; }

  void write_info(const FileInfo& info);
  FileInfo read_info() const;

  // Flushes, closes and renames to the final name. Without it the file is discarded.
  void commit();

 private:
  File() = default;
  std::string path_;
  std::unique_ptr<io::AtomicOutput> output_;
  Group root_;
};

// The schema and version of an HDF5 file without other checks ("" if it has none).
std::string file_schema(const std::string& path);

}  // namespace idem::h5
