#include "idem/io/contracts.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/strings.hpp"
#include "idem/io/atomic_output.hpp"
#include "idem/io/grains_file.hpp"
#include "idem/io/h5.hpp"
#include "idem/io/schema.hpp"
#include "idem/io/tool.hpp"
#include "idem/io/vdb.hpp"

namespace idem::io {

namespace fs = std::filesystem;

namespace {

constexpr long kAny = -1;  // an extent that is not fixed by the contract

enum class Kind { kInteger, kReal, kText };

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::kInteger: return "integers";
    case Kind::kReal: return "real numbers";
    case Kind::kText: return "text";
  }
  return "";
}

std::string shape_text(const std::vector<hsize_t>& s) {
  std::string t;
  for (auto d : s) t += cat("[", d, "]");
  return t.empty() ? "a scalar" : t;
}

std::string expected_text(const std::vector<long>& dims) {
  std::string t;
  for (auto d : dims) t += d == kAny ? std::string("[N]") : cat("[", d, "]");
  return t.empty() ? "a scalar" : t;
}

// ∞-safe relative comparison.
bool close(double a, double b, double rel) { return std::fabs(a - b) <= rel * std::max(std::fabs(a), std::fabs(b)); }

// The checks of one file; problems accumulate in `problems`.
class Checker {
 public:
  Checker(const h5::Group& root, std::string path, std::vector<std::string>& problems)
      : root_(root), path_(std::move(path)), problems_(problems) {}

  void problem(const std::string& object, const std::string& what) { problems_.push_back(cat(object, ": ", what)); }

  // ---------------------------------------------------------------- objects and their types

  bool exists(const std::string& p) const { return root_.has(p); }

  bool is_group(const std::string& p) const {
    if (!exists(p)) return false;
    h5::Id g(H5Gopen2(root_.id(), p.c_str(), H5P_DEFAULT), H5Gclose);
    return g.valid();
  }

  // A group the contract names; a problem when it is missing or something else.
  bool group(const std::string& p) {
    if (!exists(p)) {
      problem(p, "missing group");
      return false;
    }
    if (!is_group(p)) {
      problem(p, "is not a group");
      return false;
    }
    return true;
  }

  // A dataset the contract names: of kind `kind`, with extents `dims` (kAny: free; its size is
  // the rank), and, when `unit` is not null, a `unit` attribute equal to it. Returns its shape
  // when it exists as a dataset (even when the shape is wrong), nullopt otherwise.
  std::optional<std::vector<hsize_t>> dataset(const std::string& p, Kind kind, const std::vector<long>& dims,
                                              const char* unit = nullptr, bool required = true) {
    if (!exists(p)) {
      if (required) problem(p, "missing dataset");
      return std::nullopt;
    }
    h5::Id ds(H5Dopen2(root_.id(), p.c_str(), H5P_DEFAULT), H5Dclose);
    if (!ds.valid()) {
      problem(p, "is not a dataset");
      return std::nullopt;
    }
    h5::Id type(H5Dget_type(ds.get()), H5Tclose);
    const H5T_class_t c = H5Tget_class(type.get());
    const Kind got = c == H5T_INTEGER ? Kind::kInteger : c == H5T_FLOAT ? Kind::kReal : Kind::kText;
    if ((c != H5T_INTEGER && c != H5T_FLOAT && c != H5T_STRING) || got != kind) {
      // Its values cannot be read as the contract's kind: no further check of it.
      problem(p, cat("holds ", c == H5T_INTEGER || c == H5T_FLOAT || c == H5T_STRING ? kind_name(got) : "compound or other data",
                     ", expected ", kind_name(kind)));
      return std::nullopt;
    }
    h5::Id space(H5Dget_space(ds.get()), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    std::vector<hsize_t> shape(std::max(rank, 0));
    if (rank > 0) H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr);
    bool match = shape.size() == dims.size();
    for (size_t k = 0; match && k < dims.size(); ++k)
      if (dims[k] != kAny && shape[k] != static_cast<hsize_t>(dims[k])) match = false;
    if (!match) problem(p, cat("has shape ", shape_text(shape), ", expected ", expected_text(dims)));
    if (unit) check_unit(p, unit);
    return shape;
  }

  void check_unit(const std::string& p, const std::string& unit) {
    const H5T_class_t c = attr_class(p, "unit");
    if (c == H5T_NO_CLASS) {
      problem(p, cat("has no 'unit' attribute (expected '", unit, "')"));
      return;
    }
    if (c != H5T_STRING) {
      problem(p, "its 'unit' attribute is not text");
      return;
    }
    const std::string got = text_of(p, "unit");
    if (got != unit) problem(p, cat("unit is '", got, "', expected '", unit, "'"));
  }

  // The type class of attribute `name` on `object` ("" for the root); H5T_NO_CLASS if absent.
  H5T_class_t attr_class(const std::string& object, const std::string& name) const {
    if (!root_.has_attr(name, object)) return H5T_NO_CLASS;
    h5::Id obj(H5Oopen(root_.id(), object.empty() ? "." : object.c_str(), H5P_DEFAULT), H5Oclose);
    h5::Id a(H5Aopen(obj.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
    h5::Id t(H5Aget_type(a.get()), H5Tclose);
    return H5Tget_class(t.get());
  }

  std::string attr_where(const std::string& object, const std::string& name) const {
    return object.empty() ? cat("attribute '", name, "'") : cat(object, " attribute '", name, "'");
  }

  // A text attribute; its value, or nullopt (with a problem when `required`).
  std::optional<std::string> text_attr(const std::string& object, const std::string& name, bool required = true) {
    const H5T_class_t c = attr_class(object, name);
    if (c == H5T_NO_CLASS) {
      if (required) problem(attr_where(object, name), "missing");
      return std::nullopt;
    }
    if (c != H5T_STRING) {
      problem(attr_where(object, name), "is not text");
      return std::nullopt;
    }
    return text_of(object, name);
  }

  // A numeric attribute of `count` values (kAny: any number of them); its values or nullopt.
  std::optional<std::vector<double>> number_attr(const std::string& object, const std::string& name, long count = 1,
                                                 bool required = true) {
    const H5T_class_t c = attr_class(object, name);
    if (c == H5T_NO_CLASS) {
      if (required) problem(attr_where(object, name), "missing");
      return std::nullopt;
    }
    if (c != H5T_INTEGER && c != H5T_FLOAT) {
      problem(attr_where(object, name), "is not a number");
      return std::nullopt;
    }
    std::vector<double> v = root_.attr_doubles(name, object);
    if (count != kAny && v.size() != static_cast<size_t>(count)) {
      problem(attr_where(object, name), cat("has ", v.size(), " values, expected ", count));
      return std::nullopt;
    }
    for (double x : v)
      if (!std::isfinite(x)) {
        problem(attr_where(object, name), "is not finite");
        return std::nullopt;
      }
    return v;
  }

  std::optional<double> number(const std::string& object, const std::string& name, bool required = true) {
    auto v = number_attr(object, name, 1, required);
    if (!v) return std::nullopt;
    return (*v)[0];
  }

  std::vector<double> reals(const std::string& p) const { return root_.read<double>(p); }
  std::vector<std::int64_t> integers(const std::string& p) const { return root_.read<std::int64_t>(p); }

  // Member names of a group, in name order.
  std::vector<std::string> members(const std::string& p) const {
    std::vector<std::string> out;
    h5::Id g(H5Gopen2(root_.id(), p.c_str(), H5P_DEFAULT), H5Gclose);
    if (!g.valid()) return out;
    H5G_info_t info;
    if (H5Gget_info(g.get(), &info) < 0) return out;
    for (hsize_t i = 0; i < info.nlinks; ++i) {
      const ssize_t n = H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
      if (n < 0) continue;
      std::string name(static_cast<size_t>(n) + 1, '\0');
      H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT);
      name.resize(static_cast<size_t>(n));
      out.push_back(name);
    }
    return out;
  }

  // ------------------------------------------------------------------------------ value checks

  // Every value finite; `positive`: every value > 0.
  void finite(const std::string& p, const std::vector<double>& v, bool positive = false, size_t width = 1) {
    for (size_t k = 0; k < v.size(); ++k) {
      if (!std::isfinite(v[k])) {
        problem(p, cat("holds a non-finite value (row ", k / width, ")"));
        return;
      }
      if (positive && !(v[k] > 0)) {
        problem(p, cat("holds ", v[k], " at row ", k / width, ", expected > 0"));
        return;
      }
    }
  }

  // Rows of `width` values that are unit vectors, within `tol`.
  void unit_rows(const std::string& p, const std::vector<double>& v, size_t width, double tol = 1e-6) {
    for (size_t r = 0; r + width <= v.size(); r += width) {
      double s = 0;
      for (size_t k = 0; k < width; ++k) s += v[r + k] * v[r + k];
      if (!(std::fabs(std::sqrt(s) - 1) <= tol)) {
        problem(p, cat("row ", r / width, " has length ", std::sqrt(s), ", expected a unit ",
                       width == 4 ? "quaternion" : "vector"));
        return;
      }
    }
  }

  // ------------------------------------------------------------------------- common parts

  // Root attributes; returns false when the schema's major version is not `major`.
  void root_attributes(int major) {
    for (const char* a : {"schema", "schema_version", "creator", "config", "inputs"}) text_attr("", a);
    if (auto v = text_attr("", "schema_version", false)) {
      if (v->empty() || std::atoi(v->c_str()) != major)
        problem("attribute 'schema_version'", cat("is '", *v, "'; this build reads version ", major, ".x"));
    }
  }

  // The per-grain columns of grains.h5's /grains (or an assembly's /shapes) in `g`, and their
  // surface nodes in `nodes`. Returns the row count (kAny when it cannot be told) and, in `ids`,
  // the id column.
  long grain_table(const std::string& g, const std::string& nodes, std::vector<std::int64_t>* ids_out = nullptr) {
    if (!group(g)) return kAny;
    long n = kAny;
    const auto id_shape = dataset(g + "/id", Kind::kInteger, {kAny});
    if (id_shape && id_shape->size() == 1) n = static_cast<long>((*id_shape)[0]);
    struct Column {
      const char* name;
      int width;  // 0: [n]
      const char* unit;
      bool required;
      Kind kind;
    };
    const Column columns[] = {
        {"volume", 0, "m^3", true, Kind::kReal},
        {"centroid", 3, "m", true, Kind::kReal},
        {"principal_inertia", 3, "m^5", true, Kind::kReal},
        {"orientation", 4, "1", true, Kind::kReal},
        {"equivalent_diameter", 0, "m", true, Kind::kReal},
        {"axes", 3, "m", true, Kind::kReal},
        {"sphericity_krumbein", 0, "1", true, Kind::kReal},
        {"sphericity_wadell", 0, "1", true, Kind::kReal},
        {"roundness_wadell", 0, "1", true, Kind::kReal},
        {"surface_area", 0, "m^2", false, Kind::kReal},
        {"inscribed_radius", 0, "m", false, Kind::kReal},
        {"voxel_count", 0, "1", false, Kind::kInteger},
        {"touches_edge", 0, nullptr, false, Kind::kInteger},
        {"level_set_spacing", 0, "m", false, Kind::kReal},
        {"resample_factor", 0, "1", false, Kind::kReal},
        {"volume_shift", 0, "m", false, Kind::kReal},
    };
    std::map<std::string, std::pair<size_t, std::vector<double>>> values;  // real columns of the right shape: width, values
    for (const auto& c : columns) {
      const std::string p = g + "/" + c.name;
      std::vector<long> dims{n};
      if (c.width) dims.push_back(c.width);
      auto s = dataset(p, c.kind, dims, c.unit, c.required);
      if (!s) continue;
      if (n == kAny && !s->empty()) n = static_cast<long>((*s)[0]);
      const bool right = s->size() == dims.size() && static_cast<long>((*s)[0]) == n &&
                         (c.width == 0 || (*s)[1] == static_cast<hsize_t>(c.width));
      if (right && c.kind == Kind::kReal) values[c.name] = {c.width ? c.width : 1, reals(p)};
    }
    if (id_shape && id_shape->size() == 1) {
      const std::vector<std::int64_t> ids = integers(g + "/id");
      std::set<std::int64_t> seen;
      for (auto id : ids)
        if (!seen.insert(id).second) {
          problem(g + "/id", cat("holds id ", id, " twice"));
          break;
        }
      if (ids_out) *ids_out = ids;
    }
    // Invariants of the values.
    auto col = [&](const char* name) -> const std::vector<double>* {
      auto it = values.find(name);
      return it == values.end() ? nullptr : &it->second.second;
    };
    for (const auto& [name, v] : values) finite(g + "/" + name, v.second, false, v.first);
    if (auto v = col("volume")) finite(g + "/volume", *v, true);
    if (auto v = col("equivalent_diameter")) finite(g + "/equivalent_diameter", *v, true);
    if (auto v = col("level_set_spacing")) finite(g + "/level_set_spacing", *v, true);
    if (auto v = col("orientation")) unit_rows(g + "/orientation", *v, 4);
    // Principal moments of a body: positive, each at most the sum of the other two. (Their order
    // is a convention that grains a few voxels across can break: their frame is found before
    // their final level set is measured.)
    if (auto v = col("principal_inertia")) {
      for (size_t r = 0; r + 3 <= v->size(); r += 3) {
        const double a = (*v)[r], b = (*v)[r + 1], c = (*v)[r + 2];
        const double tol = 1e-9 * (a + b + c);
        if (!(a > 0 && b > 0 && c > 0) || a > b + c + tol || b > a + c + tol || c > a + b + tol) {
          problem(g + "/principal_inertia", cat("row ", r / 3, " is (", a, ", ", b, ", ", c,
                                                "), not the principal moments of a body (positive, each at most the "
                                                "sum of the other two)"));
          break;
        }
      }
    }
    // Sorted to 0.1 %: in a near-sphere (a morphed member) the semi-axes are equal but for the
    // measurement's error.
    constexpr double kOrder = 1e-3;
    if (auto v = col("axes")) {
      for (size_t r = 0; r + 3 <= v->size(); r += 3) {
        const double a = (*v)[r], b = (*v)[r + 1], c = (*v)[r + 2];
        if (!(c > 0) || b > a * (1 + kOrder) || c > b * (1 + kOrder)) {
          problem(g + "/axes", cat("row ", r / 3, " is (", a, ", ", b, ", ", c,
                                   "), expected positive semi-axes a >= b >= c"));
          break;
        }
      }
    }
    // Krumbein's (bc/a²)^(1/3) is at most 1 by construction; Wadell's sphericity and roundness
    // are measured on the discrete surface and may pass 1 by the measurement's error.
    for (const char* name : {"sphericity_krumbein", "sphericity_wadell", "roundness_wadell"})
      if (auto v = col(name)) {
        const bool bounded = std::string(name) == "sphericity_krumbein";
        for (size_t r = 0; r < v->size(); ++r)
          if (!((*v)[r] > 0) || (bounded && (*v)[r] > 1 + 1e-9)) {
            problem(g + "/" + name, cat("row ", r, " is ", (*v)[r], bounded ? ", expected a value in (0, 1]" : ", expected > 0"));
            break;
          }
      }

    // Surface nodes.
    if (!group(nodes)) return n;
    auto off = dataset(nodes + "/offset", Kind::kInteger, {n == kAny ? kAny : n + 1});
    auto pos = dataset(nodes + "/position", Kind::kReal, {kAny, 3}, "m");
    const long rows = pos && pos->size() == 2 ? static_cast<long>((*pos)[0]) : kAny;
    dataset(nodes + "/normal", Kind::kReal, {rows, 3}, "1", false);
    dataset(nodes + "/area", Kind::kReal, {rows}, "m^2", false);
    if (off && off->size() == 1) {
      const std::vector<std::int64_t> o = integers(nodes + "/offset");
      if (o.empty() || o.front() != 0) {
        problem(nodes + "/offset", "must start at 0");
      } else {
        for (size_t i = 1; i < o.size(); ++i)
          if (o[i] < o[i - 1]) {
            problem(nodes + "/offset", cat("decreases at entry ", i));
            break;
          }
        if (rows != kAny && o.back() != rows)
          problem(nodes + "/offset", cat("ends at ", o.back(), " but ", nodes, "/position has ", rows, " rows"));
      }
    }
    if (rows != kAny) finite(nodes + "/position", reals(nodes + "/position"), false, 3);
    if (exists(nodes + "/area") && rows != kAny) {
      if (auto s = root_.shape(nodes + "/area"); s.size() == 1 && static_cast<long>(s[0]) == rows)
        finite(nodes + "/area", reals(nodes + "/area"), false);
    }
    return n;
  }

  // The level sets beside the file: a grid named `names[i]` for each row, float level sets in
  // voxel units with their scale; `spacing[i]` (m, when given) is the grid's idem_spacing.
  void level_sets(const std::string& vdb, const std::vector<std::string>& names, const std::vector<double>& spacing) {
    const std::string label = fs::path(vdb).filename().string();
    std::error_code ec;
    if (!fs::exists(vdb, ec)) {
      problem(label, "missing (the level sets of this file, beside it)");
      return;
    }
    std::vector<LevelSetHeader> headers;
    try {
      headers = level_set_headers(vdb);
    } catch (const Error& e) {
      problem(label, e.what());
      return;
    }
    std::map<std::string, const LevelSetHeader*> by_name;
    for (const auto& h : headers) by_name[h.name] = &h;
    std::set<std::string> wanted(names.begin(), names.end());
    size_t missing = 0;
    std::string first_missing;
    for (size_t i = 0; i < names.size(); ++i) {
      auto it = by_name.find(names[i]);
      if (it == by_name.end()) {
        if (missing++ == 0) first_missing = names[i];
        continue;
      }
      const LevelSetHeader& h = *it->second;
      const std::string where = cat(label, " grid '", h.name, "'");
      if (h.value_type != "float") problem(where, cat("holds ", h.value_type, ", expected float"));
      if (!h.level_set_class) problem(where, "is not of class level set");
      if (h.unit != "voxel") problem(where, cat("metadata 'unit' is '", h.unit, "', expected 'voxel'"));
      if (!(h.spacing > 0) || !std::isfinite(h.spacing))
        problem(where, "has no valid 'idem_spacing' metadata (m per voxel)");
      else if (i < spacing.size() && !close(h.spacing, spacing[i], 1e-9))
        problem(where, cat("idem_spacing is ", h.spacing, " m, the file's level_set_spacing ", spacing[i], " m"));
      if (!h.has_origin) problem(where, "has no 'idem_origin' metadata");
      if (!h.has_dense_dims) problem(where, "has no 'idem_dense_dims' metadata");
    }
    if (missing) problem(label, cat("has no grid for ", missing, " of the ", names.size(), " rows (first: '", first_missing, "')"));
    for (const auto& h : headers)
      if (!wanted.count(h.name)) {
        problem(label, cat("grid '", h.name, "' belongs to no row of the file"));
        break;
      }
  }

  // The HDF datasets an .xdmf refers to: each in this file, present, with the dimensions it
  // states; `frames` (when >= 0) Time elements.
  void xdmf(const std::string& xdmf_path, long frames) {
    const std::string label = fs::path(xdmf_path).filename().string();
    std::error_code ec;
    if (!fs::exists(xdmf_path, ec)) {
      problem(label, "missing (it opens this file in ParaView, beside it)");
      return;
    }
    std::string text;
    try {
      text = read_text_file(xdmf_path);
    } catch (const Error& e) {
      problem(label, e.what());
      return;
    }
    const std::string own = fs::path(path_).filename().string();
    size_t refs = 0, bad = 0;
    for (size_t at = text.find("<DataItem"); at != std::string::npos; at = text.find("<DataItem", at + 1)) {
      const size_t close_tag = text.find('>', at);
      if (close_tag == std::string::npos) break;
      const std::string tag = text.substr(at, close_tag - at);
      if (tag.find("Format=\"HDF\"") == std::string::npos) continue;
      const size_t end = text.find("</DataItem>", close_tag);
      if (end == std::string::npos) break;
      std::string ref = text.substr(close_tag + 1, end - close_tag - 1);
      ref.erase(0, ref.find_first_not_of(" \t\n"));
      ref.erase(ref.find_last_not_of(" \t\n") + 1);
      ++refs;
      const size_t colon = ref.find(':');
      const std::string file = colon == std::string::npos ? "" : ref.substr(0, colon);
      const std::string dset = colon == std::string::npos ? ref : ref.substr(colon + 1);
      auto report = [&](const std::string& what) {
        if (bad++ == 0) problem(label, what);
      };
      if (file != own) {
        report(cat("refers to '", ref, "', not to ", own));
        continue;
      }
      if (!exists(dset)) {
        report(cat("refers to ", dset, ", which ", own, " does not hold"));
        continue;
      }
      std::vector<hsize_t> dims;
      const size_t d = tag.find("Dimensions=\"");
      if (d != std::string::npos) {
        std::istringstream in(tag.substr(d + 12, tag.find('"', d + 12) - d - 12));
        hsize_t x;
        while (in >> x) dims.push_back(x);
      }
      const std::vector<hsize_t> shape = root_.shape(dset);
      if (dims != shape) report(cat("gives ", dset, " as ", shape_text(dims), ", the file holds ", shape_text(shape)));
    }
    if (bad > 1) problem(label, cat(bad - 1, bad == 2 ? " more reference is wrong" : " more references are wrong"));
    if (refs == 0) problem(label, "refers to no dataset");
    if (frames >= 0) {
      long times = 0;
      for (size_t at = text.find("<Time "); at != std::string::npos; at = text.find("<Time ", at + 1)) ++times;
      if (times != frames) problem(label, cat("has ", times, " time steps, the file ", frames, " frames"));
    }
  }

  // An H5MD time series (a group with step [F], time [F] in s, value [F]…): the value's extents
  // after the frame axis are `inner`; returns F (kAny when it cannot be told).
  long series(const std::string& g, const std::vector<long>& inner, const char* unit, long frames = kAny) {
    if (!group(g)) return kAny;
    auto step = dataset(g + "/step", Kind::kInteger, {frames});
    if (frames == kAny && step && step->size() == 1) frames = static_cast<long>((*step)[0]);
    auto time = dataset(g + "/time", Kind::kReal, {frames}, "s");
    if (frames == kAny && time && time->size() == 1) frames = static_cast<long>((*time)[0]);
    std::vector<long> dims{frames};
    dims.insert(dims.end(), inner.begin(), inner.end());
    dataset(g + "/value", Kind::kReal, dims, unit);
    if (time && time->size() == 1 && static_cast<long>((*time)[0]) == frames) {
      const std::vector<double> t = reals(g + "/time");
      finite(g + "/time", t);
      for (size_t k = 1; k < t.size(); ++k)
        if (t[k] < t[k - 1]) {
          problem(g + "/time", cat("decreases at frame ", k));
          break;
        }
    }
    return frames;
  }

  // ----------------------------------------------------------------------------- contracts

  void labels() {
    root_attributes(schema::kLabels.major);
    auto s = dataset("/labels", Kind::kInteger, {kAny, kAny, kAny}, "1");
    if (s) {
      h5::Id ds(H5Dopen2(root_.id(), "/labels", H5P_DEFAULT), H5Dclose);
      h5::Id t(H5Dget_type(ds.get()), H5Tclose);
      if (H5Tget_class(t.get()) == H5T_INTEGER && (H5Tget_size(t.get()) != 4 || H5Tget_sign(t.get()) != H5T_SGN_NONE))
        problem("/labels", cat("holds ", H5Tget_size(t.get()) * 8, "-bit ", H5Tget_sign(t.get()) == H5T_SGN_NONE ? "unsigned" : "signed",
                               " integers, expected uint32"));
    }
    auto vs = number("/labels", "voxel_size", false);
    if (!vs) vs = number("", "voxel_size", false);
    if (!vs) problem("/labels", "no 'voxel_size' attribute (m) on /labels or the root");
    else if (!(*vs > 0)) problem("/labels", cat("voxel_size is ", *vs, ", expected > 0 (m)"));
    if (auto z = number_attr("/labels", "voxel_size_zyx", 3, false))
      for (double h : *z)
        if (!(h > 0)) {
          problem("/labels attribute 'voxel_size_zyx'", "expected three voxel edges > 0 (m)");
          break;
        }
    if (!group("/grains")) return;
    auto id = dataset("/grains/id", Kind::kInteger, {kAny});
    const long n = id && id->size() == 1 ? static_cast<long>((*id)[0]) : kAny;
    auto count = dataset("/grains/voxel_count", Kind::kInteger, {n});
    dataset("/grains/on_border", Kind::kInteger, {n}, nullptr, false);  // segment's
    // synth-ct's truth: the nominal shape of each label.
    dataset("/grains/nominal_centre", Kind::kReal, {n, 3}, "m", false);
    dataset("/grains/nominal_orientation", Kind::kReal, {n, 4}, nullptr, false);
    dataset("/grains/nominal_diameter", Kind::kReal, {n}, "m", false);
    dataset("/grains/kind", Kind::kInteger, {n}, nullptr, false);
    if (!id || !count || !s || s->size() != 3 || id->size() != 1 || count->size() != 1 || (*count)[0] != (*id)[0]) return;
    const std::vector<std::int64_t> ids = integers("/grains/id"), counts = integers("/grains/voxel_count");
    for (size_t i = 0; i < ids.size(); ++i) {
      if (ids[i] <= 0 || (i > 0 && ids[i] <= ids[i - 1])) {
        problem("/grains/id", cat("row ", i, " is ", ids[i], ": expected ids > 0 in ascending order"));
        return;
      }
    }
    // The counts against the volume itself.
    const std::vector<std::uint32_t> volume = root_.read<std::uint32_t>("/labels");
    std::map<std::uint32_t, std::int64_t> in_volume;
    std::uint32_t last = 0;
    std::int64_t run = 0;
    for (std::uint32_t l : volume) {
      if (l == last) {
        ++run;
        continue;
      }
      if (last) in_volume[last] += run;
      last = l;
      run = 1;
    }
    if (last) in_volume[last] += run;
    if (in_volume.size() != ids.size())
      problem("/grains/id", cat("lists ", ids.size(), " labels, /labels holds ", in_volume.size()));
    for (size_t i = 0; i < ids.size(); ++i) {
      auto it = in_volume.find(static_cast<std::uint32_t>(ids[i]));
      const std::int64_t got = it == in_volume.end() ? 0 : it->second;
      if (got != counts[i]) {
        problem("/grains/voxel_count", cat("label ", ids[i], " has ", counts[i], " voxels here, ", got, " in /labels"));
        return;
      }
    }
  }

  void grains() {
    root_attributes(schema::kGrains.major);
    std::vector<std::int64_t> ids;
    const long n = grain_table("/grains", "/nodes", &ids);
    if (group("/skipped")) {
      auto id = dataset("/skipped/id", Kind::kInteger, {kAny});
      const long k = id && id->size() == 1 ? static_cast<long>((*id)[0]) : kAny;
      dataset("/skipped/voxel_count", Kind::kInteger, {k}, "1");
      dataset("/skipped/reason", Kind::kText, {k});
      if (id && id->size() == 1) {
        const std::set<std::int64_t> built(ids.begin(), ids.end());
        for (auto s : integers("/skipped/id"))
          if (built.count(s)) {
            problem("/skipped/id", cat("label ", s, " is both built (/grains/id) and skipped"));
            break;
          }
      }
    }
    const std::string vdb = level_set_path(path_);
    if (auto ls = text_attr("", "level_sets"))
      if (*ls != fs::path(vdb).filename().string())
        problem("attribute 'level_sets'", cat("is '", *ls, "', expected '", fs::path(vdb).filename().string(), "'"));
    if (n == kAny || ids.size() != static_cast<size_t>(n)) return;
    std::vector<std::string> names;
    for (auto id : ids) names.push_back(level_set_name(static_cast<std::uint32_t>(id)));
    std::vector<double> spacing;
    if (exists("/grains/level_set_spacing") && root_.shape("/grains/level_set_spacing") == std::vector<hsize_t>{static_cast<hsize_t>(n)})
      spacing = reals("/grains/level_set_spacing");
    level_sets(vdb, names, spacing);
  }

  void assembly() {
    root_attributes(schema::kAssembly.major);
    if (auto m = number("", "morphology"); m && (!(*m >= 1) || *m != std::floor(*m)))
      problem("attribute 'morphology'", cat("is ", *m, ", expected a member number 1, 2, …"));
    if (auto b = number("", "blend"); b && !(*b >= 0 && *b <= 1))
      problem("attribute 'blend'", cat("is ", *b, ", expected a value in [0, 1]"));
    number("", "mean_sphericity");
    number("", "mean_sphericity_wadell");
    number("", "mean_roundness");
    text_attr("", "source");
    const long ns = grain_table("/shapes", "/shapes/nodes");
    if (group("/grains")) {
      auto shape = dataset("/grains/shape", Kind::kInteger, {kAny});
      const long n = shape && shape->size() == 1 ? static_cast<long>((*shape)[0]) : kAny;
      const std::pair<const char*, std::pair<int, const char*>> columns[] = {
          {"position", {3, "m"}}, {"orientation", {4, "1"}}, {"velocity", {3, "m/s"}}, {"angular_velocity", {3, "rad/s"}}};
      for (const auto& [name, wu] : columns) {
        const std::string p = cat("/grains/", name);
        auto s = dataset(p, Kind::kReal, {n, wu.first}, wu.second);
        if (s && s->size() == 2 && static_cast<long>((*s)[0]) == n && (*s)[1] == static_cast<hsize_t>(wu.first)) {
          const std::vector<double> v = reals(p);
          finite(p, v, false, wu.first);
          if (wu.first == 4) unit_rows(p, v, 4);
        }
      }
      if (shape && shape->size() == 1 && ns != kAny)
        for (auto s : integers("/grains/shape"))
          if (s < 0 || s >= ns) {
            problem("/grains/shape", cat("refers to shape ", s, ", /shapes has ", ns, " rows"));
            break;
          }
    }
    if (group("/walls")) {
      auto point = dataset("/walls/point", Kind::kReal, {kAny, 3}, "m");
      const long w = point && point->size() == 2 ? static_cast<long>((*point)[0]) : kAny;
      auto normal = dataset("/walls/normal", Kind::kReal, {w, 3}, "1");
      dataset("/walls/velocity", Kind::kReal, {w, 3}, "m/s");
      dataset("/walls/release_time", Kind::kReal, {w}, "s");
      if (normal && normal->size() == 2 && (*normal)[1] == 3) unit_rows("/walls/normal", reals("/walls/normal"), 3);
    }
    if (group("/material")) {
      const std::pair<const char*, const char*> m[] = {{"density", "kg/m^3"},
                                                       {"friction", "1"},
                                                       {"normal_stiffness", "N/m"},
                                                       {"shear_stiffness", "N/m"},
                                                       {"global_damping", "1/s"}};
      for (const auto& [name, unit] : m) {
        const std::string p = cat("/material/", name);
        auto s = dataset(p, Kind::kReal, {1}, unit);
        if (!s || *s != std::vector<hsize_t>{1}) continue;
        const double v = reals(p)[0];
        const bool positive = std::string(name) != "friction" && std::string(name) != "global_damping";
        if (!std::isfinite(v) || v < 0 || (positive && v == 0))
          problem(p, cat("is ", v, ", expected ", positive ? "> 0" : ">= 0"));
      }
    }
    const std::string vdb = level_set_path(path_);
    if (auto ls = text_attr("", "level_sets"))
      if (*ls != fs::path(vdb).filename().string())
        problem("attribute 'level_sets'", cat("is '", *ls, "', expected '", fs::path(vdb).filename().string(), "'"));
    if (ns == kAny) return;
    std::vector<std::string> names;
    for (long s = 0; s < ns; ++s) names.push_back(level_set_name(static_cast<std::uint32_t>(s + 1)));
    std::vector<double> spacing;
    if (exists("/shapes/level_set_spacing") &&
        root_.shape("/shapes/level_set_spacing") == std::vector<hsize_t>{static_cast<hsize_t>(ns)})
      spacing = reals("/shapes/level_set_spacing");
    level_sets(vdb, names, spacing);
  }

  void run() {
    root_attributes(schema::kRun.major);
    // H5MD 1.1 header.
    if (group("/h5md")) {
      if (auto v = number_attr("/h5md", "version", 2); v && ((*v)[0] != 1 || (*v)[1] != 1))
        problem("/h5md attribute 'version'", cat("is [", (*v)[0], ", ", (*v)[1], "], expected [1, 1]"));
      if (group("/h5md/author")) text_attr("/h5md/author", "name");
      if (group("/h5md/creator")) {
        text_attr("/h5md/creator", "name");
        text_attr("/h5md/creator", "version");
      }
    }
    // The grains.
    long frames = kAny, n = kAny;
    if (group("/particles/grains")) {
      if (group("/particles/grains/box"))
        if (auto d = number("/particles/grains/box", "dimension"); d && *d != 3)
          problem("/particles/grains/box attribute 'dimension'", cat("is ", *d, ", expected 3"));
      const std::pair<const char*, std::pair<int, const char*>> fields[] = {
          {"position", {3, "m"}}, {"orientation", {4, nullptr}}, {"velocity", {3, "m/s"}}, {"angular_velocity", {3, "rad/s"}}};
      for (const auto& [name, wu] : fields) {
        const std::string g = cat("/particles/grains/", name);
        if (n == kAny && exists(g + "/value") && root_.shape(g + "/value").size() == 3)
          n = static_cast<long>(root_.shape(g + "/value")[1]);
        const long f = series(g, {n, wu.first}, wu.second, frames);
        if (frames == kAny) frames = f;
        if (frames != kAny && n != kAny && exists(g + "/value") &&
            root_.shape(g + "/value") == std::vector<hsize_t>{static_cast<hsize_t>(frames), static_cast<hsize_t>(n),
                                                              static_cast<hsize_t>(wu.first)}) {
          const std::vector<double> v = reals(g + "/value");
          finite(g + "/value", v, false, static_cast<size_t>(wu.first) * std::max<long>(n, 1));
          if (wu.first == 4 && n > 0) unit_rows(g + "/value", v, 4);
        }
      }
    }
    // The observables: every series, and the two the analysis needs.
    if (group("/observables")) {
      const std::map<std::string, std::string> units = {
          {"kinetic_energy_x", "J"}, {"kinetic_energy_y", "J"},      {"kinetic_energy_z", "J"},
          {"kinetic_energy_rotational", "J"}, {"max_overlap", "m"}, {"contact_nodes", "1"},
          {"contact_pairs", "1"},    {"elastic_energy", "J"},       {"kinetic_energy", "J"},
          {"max_divergence", "1/s"}, {"max_velocity", "m/s"}};
      for (const char* name : {"kinetic_energy_x", "kinetic_energy_z"})
        if (!exists(cat("/observables/", name))) problem(cat("/observables/", name), "missing group");
      std::vector<std::string> groups{"/observables"};
      if (is_group("/observables/fluid")) groups.push_back("/observables/fluid");
      for (const auto& parent : groups)
        for (const auto& m : members(parent)) {
          const std::string g = parent + "/" + m;
          if (g == "/observables/fluid" || !is_group(g)) continue;
          auto u = units.find(m);
          series(g, {}, nullptr);
          if (exists(g + "/value")) {
            if (u != units.end()) check_unit(g + "/value", u->second);
            else if (!root_.has_attr("unit", g + "/value")) problem(g + "/value", "has no 'unit' attribute");
          }
        }
    }
    // What acted on the run.
    std::string condition;
    if (n > 0 || exists("/parameters")) {
      if (group("/parameters")) {
        const std::string p = "/parameters";
        if (auto c = text_attr(p, "condition")) {
          condition = *c;
          if (condition != "dry" && condition != "wet")
            problem("/parameters attribute 'condition'", cat("is '", condition, "', expected dry or wet"));
        }
        if (auto g = number(p, "grains"); g && n != kAny && *g != n)
          problem("/parameters attribute 'grains'", cat("is ", *g, ", the frames hold ", n, " grains"));
        for (const char* a : {"time_step", "critical_time_step", "density", "normal_stiffness", "shear_stiffness"})
          if (auto v = number(p, a); v && !(*v > 0))
            problem(cat("/parameters attribute '", a, "'"), cat("is ", *v, ", expected > 0"));
        for (const char* a : {"friction", "global_damping", "mean_diameter"})
          if (auto v = number(p, a); v && *v < 0)
            problem(cat("/parameters attribute '", a, "'"), cat("is ", *v, ", expected >= 0"));
        for (const char* a : {"morphology", "mean_sphericity", "mean_sphericity_wadell", "mean_roundness"}) number(p, a);
        number_attr(p, "gravity", 3);
        text_attr(p, "source");
        dataset(p + "/grain_shape", Kind::kInteger, {n});
        if (auto s = dataset(p + "/grain_mass", Kind::kReal, {n}, "kg"); s && s->size() == 1)
          finite(p + "/grain_mass", reals(p + "/grain_mass"), true);
        dataset(p + "/grain_diameter", Kind::kReal, {n}, "m");
        auto wp = dataset(p + "/wall_point", Kind::kReal, {kAny, 3}, "m");
        const long w = wp && wp->size() == 2 ? static_cast<long>((*wp)[0]) : kAny;
        dataset(p + "/wall_normal", Kind::kReal, {w, 3}, "1");
        dataset(p + "/wall_release_time", Kind::kReal, {w}, "s");
        if (exists(p + "/wall_friction")) dataset(p + "/wall_friction", Kind::kReal, {w}, "1");
      }
    }
    // The fluid.
    const bool fluid = exists("/fields/fluid");
    if (condition == "wet" && !fluid) problem("/fields/fluid", "missing group (a wet run holds the fluid's fields)");
    if (condition == "dry" && fluid) problem("/fields/fluid", "present in a dry run (/parameters says condition dry)");
    if (!fluid) return;
    if (!group("/fields/fluid")) return;
    long fframes = kAny;
    std::vector<long> cells{kAny, kAny, kAny};  // z, y, x
    if (exists("/fields/fluid/pressure/value")) {
      const auto s = root_.shape("/fields/fluid/pressure/value");
      if (s.size() == 4) cells = {static_cast<long>(s[1]), static_cast<long>(s[2]), static_cast<long>(s[3])};
    }
    const std::pair<const char*, std::pair<bool, const char*>> fields[] = {
        {"velocity", {true, "m/s"}}, {"pressure", {false, "Pa"}}, {"void_fraction", {false, nullptr}}};
    std::optional<std::vector<double>> spacing;
    for (const auto& [name, vu] : fields) {
      const std::string g = cat("/fields/fluid/", name);
      std::vector<long> inner = cells;
      if (vu.first) inner.push_back(3);
      const long f = series(g, inner, vu.second, fframes);
      if (fframes == kAny) fframes = f;
      if (!exists(g)) continue;
      auto o = number_attr(g, "origin", 3);
      auto h = number_attr(g, "spacing", 3);
      if (h) {
        for (double x : *h)
          if (!(x > 0)) {
            problem(g + " attribute 'spacing'", "expected three cell edges > 0 (m)");
            break;
          }
        if (!spacing) spacing = h;
      }
      (void)o;
    }
    if (exists("/parameters/fluid") && is_group("/parameters/fluid")) {
      const std::string p = "/parameters/fluid";
      for (const char* a : {"density", "kinematic_viscosity", "cells_per_diameter"}) number(p, a);
      for (const char* a : {"box_min", "box_max"}) number_attr(p, a, 3);
      text_attr(p, "imposition");
      text_attr(p, "internal_inertia");
      if (auto c = number_attr(p, "cells", 3); c && cells[0] != kAny &&
                                                ((*c)[0] != cells[2] || (*c)[1] != cells[1] || (*c)[2] != cells[0]))
        problem("/parameters/fluid attribute 'cells'", cat("is [", (*c)[0], ", ", (*c)[1], ", ", (*c)[2], "], the fields have ",
                                                           cells[2], " x ", cells[1], " x ", cells[0], " cells"));
      if (auto h = number_attr(p, "spacing", 3); h && spacing)
        for (int a = 0; a < 3; ++a)
          if (!close((*h)[a], (*spacing)[a], 1e-12)) {
            problem("/parameters/fluid attribute 'spacing'", "differs from the fields' spacing");
            break;
          }
    } else if (condition == "wet") {
      problem("/parameters/fluid", "missing group (a wet run records its fluid there)");
    }
    if (group("/observables/fluid"))
      for (const char* name : {"kinetic_energy", "max_divergence", "max_velocity"})
        if (!exists(cat("/observables/fluid/", name))) problem(cat("/observables/fluid/", name), "missing group");
    fs::path x(path_);
    x.replace_extension(".xdmf");
    xdmf(x.string(), fframes);
  }

  void checkpoint() {
    root_attributes(1);
    for (const char* a : {"step", "time", "time_step", "next_frame"}) number("", a);
    long n = kAny;
    if (group("/state")) {
      auto x = dataset("/state/position", Kind::kReal, {kAny, 3});
      if (x && x->size() == 2) n = static_cast<long>((*x)[0]);
      for (const char* name : {"velocity", "body_momentum", "start_position"})
        dataset(cat("/state/", name), Kind::kReal, {n, 3});
      if (auto q = dataset("/state/orientation", Kind::kReal, {n, 4}); q && q->size() == 2 && (*q)[1] == 4)
        unit_rows("/state/orientation", reals("/state/orientation"), 4);
      dataset("/state/wall_active", Kind::kInteger, {kAny});
      if (n != kAny && x && (*x)[1] == 3) finite("/state/position", reals("/state/position"), false, 3);
    }
    if (group("/history")) {
      auto key = dataset("/history/key", Kind::kInteger, {kAny});
      const long h = key && key->size() == 1 ? static_cast<long>((*key)[0]) : kAny;
      auto off = dataset("/history/offset", Kind::kInteger, {h == kAny ? kAny : h + 1});
      auto node = dataset("/history/node", Kind::kInteger, {kAny});
      const long e = node && node->size() == 1 ? static_cast<long>((*node)[0]) : kAny;
      dataset("/history/force", Kind::kReal, {e, 3});
      if (off && off->size() == 1 && e != kAny) {
        const std::vector<std::int64_t> o = integers("/history/offset");
        bool okay = !o.empty() && o.front() == 0 && o.back() == e;
        for (size_t i = 1; okay && i < o.size(); ++i) okay = o[i] >= o[i - 1];
        if (!okay) problem("/history/offset", cat("expected offsets from 0 up to the ", e, " rows of /history/node"));
      }
    }
    if (group("/recording")) {
      auto t = dataset("/recording/frame_time", Kind::kReal, {kAny});
      const long f = t && t->size() == 1 ? static_cast<long>((*t)[0]) : kAny;
      dataset("/recording/frame_step", Kind::kInteger, {f});
      const std::pair<const char*, int> fields[] = {{"position", 3}, {"orientation", 4}, {"velocity", 3}, {"angular_velocity", 3}};
      for (const auto& [name, w] : fields) dataset(cat("/recording/", name), Kind::kReal, {f, n, w});
      auto ot = dataset("/recording/observable_time", Kind::kReal, {kAny});
      const long s = ot && ot->size() == 1 ? static_cast<long>((*ot)[0]) : kAny;
      dataset("/recording/observable_step", Kind::kInteger, {s});
      for (const auto& m : members("/recording"))
        if (m.rfind("observable_", 0) == 0 && m != "observable_time" && m != "observable_step")
          dataset("/recording/" + m, Kind::kReal, {s});
    }
  }

  void paraview_frames() {
    root_attributes(1);
    text_attr("", "run");
    auto t = dataset("/time", Kind::kReal, {kAny}, "s");
    const long f = t && t->size() == 1 ? static_cast<long>((*t)[0]) : kAny;
    auto h = dataset("/initial_height", Kind::kReal, {kAny}, "m");
    const long n = h && h->size() == 1 ? static_cast<long>((*h)[0]) : kAny;
    dataset("/grain_diameter", Kind::kReal, {n}, "m");
    if (auto c = dataset("/connectivity", Kind::kInteger, {n}); c && c->size() == 1) {
      const std::vector<std::int64_t> v = integers("/connectivity");
      for (size_t i = 0; i < v.size(); ++i)
        if (v[i] != static_cast<std::int64_t>(i)) {
          problem("/connectivity", cat("entry ", i, " is ", v[i], ", expected ", i, " (vertex i is point i)"));
          break;
        }
    }
    if (!group("/frames") || f == kAny) return;
    const std::vector<std::string> present = members("/frames");
    if (static_cast<long>(present.size()) != f)
      problem("/frames", cat("holds ", present.size(), " frames, /time has ", f));
    for (long k = 0; k < f; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "/frames/%06ld", k);
      if (!exists(name)) {
        problem(name, "missing group");
        break;
      }
      const size_t before = problems_.size();
      dataset(cat(name, "/position"), Kind::kReal, {n, 3}, "m");
      dataset(cat(name, "/velocity"), Kind::kReal, {n, 3}, "m/s");
      dataset(cat(name, "/angular_velocity"), Kind::kReal, {n, 3}, "rad/s");
      dataset(cat(name, "/speed"), Kind::kReal, {n}, "m/s");
      if (problems_.size() != before) break;  // one frame's problems stand for all
    }
    fs::path p(path_);
    std::string stem = p.stem().string();  // RUN.paraview
    const std::string suffix = ".paraview";
    if (stem.size() > suffix.size() && stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) == 0)
      stem.resize(stem.size() - suffix.size());
    xdmf((p.parent_path() / (stem + ".xdmf")).string(), f);
  }

 private:
  std::string text_of(const std::string& object, const std::string& name) const {
    return root_.attr_string(name, object);
  }

  const h5::Group& root_;
  std::string path_;
  std::vector<std::string>& problems_;
};

}  // namespace

const std::vector<std::string>& checked_schemas() {
  static const std::vector<std::string> kSchemas = {schema::kLabels.name,   schema::kGrains.name,
                                                    schema::kAssembly.name, schema::kRun.name,
                                                    "idem/checkpoint",      "idem/paraview-frames"};
  return kSchemas;
}

ContractReport check_file(const std::string& path) {
  ContractReport r;
  r.path = path;
  std::optional<h5::File> file;
  try {
    file.emplace(h5::File::open(path));
  } catch (const Error& e) {
    // File::open's message names the path already; keep what follows it.
    std::string m = e.what();
    const std::string prefix = cat("cannot open '", path, "': ");
    if (m.rfind(prefix, 0) == 0) m = "cannot open: " + m.substr(prefix.size());
    r.problems.push_back(m);
    return r;
  }
  r.opened = true;
  const h5::Group& root = file->root();
  Checker c(root, path, r.problems);
  try {
    const bool has_schema = root.has_attr("schema");
    if (has_schema) r.schema = root.attr_string("schema");
    if (root.has_attr("schema_version")) r.schema_version = root.attr_string("schema_version");
    if (!has_schema) {
      c.problem("attribute 'schema'", cat("missing: not an idem file (idem's files are ", join(checked_schemas()), ")"));
    } else if (r.schema == schema::kLabels.name) {
      c.labels();
    } else if (r.schema == schema::kGrains.name) {
      c.grains();
    } else if (r.schema == schema::kAssembly.name) {
      c.assembly();
    } else if (r.schema == schema::kRun.name) {
      c.run();
    } else if (r.schema == "idem/checkpoint") {
      c.checkpoint();
    } else if (r.schema == "idem/paraview-frames") {
      c.paraview_frames();
    } else {
      c.problem("attribute 'schema'", cat("is '", r.schema, "', which has no contract here (known: ", join(checked_schemas()), ")"));
    }
  } catch (const std::exception& e) {
    r.problems.push_back(cat("reading failed: ", e.what()));
  }
  return r;
}

void run_check_files(Context& ctx) {
  if (!ctx.output().empty()) throw UsageError("check-files writes no file: leave out -o");
  size_t bad = 0, problems = 0;
  for (const auto& path : ctx.inputs()) {
    const ContractReport r = check_file(path);
    if (r.ok()) {
      std::cout << path << ": ok (" << r.schema << " " << r.schema_version << ")\n";
      continue;
    }
    ++bad;
    problems += r.problems.size();
    for (const auto& p : r.problems) std::cout << path << ": " << p << "\n";
  }
  std::cout.flush();
  const size_t n = ctx.inputs().size();
  if (bad)
    throw SchemaError(cat(bad, " of ", n, " file", n == 1 ? "" : "s", " break", bad == 1 ? "s" : "", " the contract (",
                          problems, " problem", problems == 1 ? "" : "s", "; docs/file-formats.md describes each file)"));
  log::info(n, " file", n == 1 ? "" : "s", " checked: ", n == 1 ? "it meets its" : "each meets its", " contract");
}

}  // namespace idem::io
