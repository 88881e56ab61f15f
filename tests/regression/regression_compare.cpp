// regression_compare: compares the results in a run file with those in a reference run file.
//
//   regression_compare [options] RUN.h5 REFERENCE.h5
//
// What is compared: every numeric dataset in the file and every numeric attribute of a group or
// dataset, wherever it lies (/particles, /observables, /fields, /parameters, ...). Items are
// named by their path, attributes as PATH@NAME ("/parameters@time_step"). Left out, as metadata
// rather than results: the root's attributes (creator, version, config, inputs), the /h5md group
// (author and creator), and every string-valued dataset or attribute (units, descriptions, the
// input's path). Integers are read as 64-bit signed, floating point as double (exact for both).
//
// An item passes when its shape and kind (integer or floating point) match the reference and each
// of its values is bit-identical to the reference's, or, where a tolerance is given for it,
// when |run - ref| <= abs or |run - ref| <= rel * |ref|. The default is no tolerance: equal bit for
// bit (so 0.0 and -0.0 differ, and NaN equals NaN only with the same bits). An item of the
// reference that the run lacks fails (missing). An item of the run that the reference lacks (extra:
// a result added since the reference was made) is named and passes, having nothing to be compared
// with; --no-extra makes it fail.
//
// Tolerances: --tolerance PATTERN=ABS[,REL] (repeatable) or --tolerances FILE, whose lines read
// "PATTERN ABS [REL] [# reason]" ('#' starts a comment, blank lines are skipped). A PATTERN is an
// item's path, or a prefix of paths when it ends with '*'. Where several match, an exact path wins,
// then the longest prefix; a PATTERN given again (by a later flag or file) replaces its tolerance.
// --ignore PATTERN (repeatable, same patterns) leaves items out of the comparison altogether.
//
// Output (stdout): one line per item: its status, its name, its shape, then "identical", or the
// largest absolute difference, the largest relative difference (|run - ref| / |ref|, inf where
// ref is 0 and run is not) and how many values differ; and the tolerance applied, if any. Then a
// summary line.
// Exit status: 0 when every item passes, 1 when one fails, 2 on a usage error or a file that
// cannot be read.
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "idem/io/h5.hpp"

namespace {

using idem::h5::Id;

struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One numeric dataset or attribute, read whole.
struct Item {
  bool integer = false;
  std::vector<hsize_t> shape;
  std::vector<double> real;         // floating point values
  std::vector<std::int64_t> whole;  // integer values
};

struct Tolerance {
  double abs = 0;
  double rel = 0;
  bool any() const { return abs > 0 || rel > 0; }
};

// A pattern: an exact path, or a prefix when it ends with '*'.
struct Pattern {
  std::string text;
  bool matches(const std::string& name) const {
    if (!text.empty() && text.back() == '*') return name.compare(0, text.size() - 1, text, 0, text.size() - 1) == 0;
    return name == text;
  }
  // Exact paths rank above every prefix, longer prefixes above shorter ones.
  size_t rank() const { return !text.empty() && text.back() == '*' ? text.size() - 1 : std::string::npos; }
};

std::string shape_text(const std::vector<hsize_t>& s) {
  if (s.empty()) return "scalar";
  std::string t;
  for (size_t i = 0; i < s.size(); ++i) t += (i ? "x" : "") + std::to_string(s[i]);
  return t;
}

std::string join(const std::string& group, const std::string& name) {
  return group == "/" ? "/" + name : group + "/" + name;
}

// Reads all of an integer or floating point dataset or attribute; false for other types.
bool read_numeric(hid_t type, hid_t space, const std::function<herr_t(hid_t, void*)>& read, const std::string& name,
                  Item& item) {
  const H5T_class_t cls = H5Tget_class(type);
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) return false;
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) throw Failure(name + ": cannot read its shape");
  item.shape.assign(static_cast<size_t>(rank), 0);
  if (rank > 0) H5Sget_simple_extent_dims(space, item.shape.data(), nullptr);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n < 0) throw Failure(name + ": cannot read its size");
  item.integer = cls == H5T_INTEGER;
  herr_t status = 0;
  if (item.integer) {
    item.whole.resize(static_cast<size_t>(n));
    if (n > 0) status = read(H5T_NATIVE_INT64, item.whole.data());
  } else {
    item.real.resize(static_cast<size_t>(n));
    if (n > 0) status = read(H5T_NATIVE_DOUBLE, item.real.data());
  }
  if (status < 0) throw Failure(name + ": cannot read its values");
  return true;
}

struct AttrVisit {
  std::string owner;
  std::map<std::string, Item>* items;
  std::string error;  // set by the callback, which must not throw through HDF5's C frames
};

herr_t visit_attribute(hid_t location, const char* name, const H5A_info_t*, void* data) {
  auto* v = static_cast<AttrVisit*>(data);
  try {
    const std::string full = v->owner + "@" + name;
    Id attr(H5Aopen(location, name, H5P_DEFAULT), H5Aclose);
    if (!attr.valid()) throw Failure(full + ": cannot open");
    Id type(H5Aget_type(attr.get()), H5Tclose);
    Id space(H5Aget_space(attr.get()), H5Sclose);
    Item item;
    auto read = [&](hid_t mem, void* buf) { return H5Aread(attr.get(), mem, buf); };
    if (read_numeric(type.get(), space.get(), read, full, item)) (*v->items)[full] = std::move(item);
    return 0;
  } catch (const std::exception& e) {
    v->error = e.what();
    return -1;
  }
}

void read_attributes(hid_t object, const std::string& path, std::map<std::string, Item>& items) {
  AttrVisit v{path, &items, {}};
  hsize_t index = 0;
  if (H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_INC, &index, visit_attribute, &v) < 0)
    throw Failure(v.error.empty() ? path + ": cannot list its attributes" : v.error);
}

// Every numeric item under `group` (at `path`), recursively, in name order.
void read_group(hid_t group, const std::string& path, std::map<std::string, Item>& items) {
  H5G_info_t info;
  if (H5Gget_info(group, &info) < 0) throw Failure(path + ": cannot list it");
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len = H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) throw Failure(path + ": cannot list it");
    std::string name(static_cast<size_t>(len) + 1, '\0');
    H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT);
    name.resize(static_cast<size_t>(len));
    const std::string full = join(path, name);
    if (full == "/h5md") continue;  // H5MD's author and creator: metadata
    Id object(H5Oopen(group, name.c_str(), H5P_DEFAULT), H5Oclose);
    if (!object.valid()) throw Failure(full + ": cannot open (a dangling link?)");
    const H5I_type_t kind = H5Iget_type(object.get());
    if (kind == H5I_GROUP) {
      read_attributes(object.get(), full, items);
      read_group(object.get(), full, items);
    } else if (kind == H5I_DATASET) {
      read_attributes(object.get(), full, items);
      Id type(H5Dget_type(object.get()), H5Tclose);
      Id space(H5Dget_space(object.get()), H5Sclose);
      Item item;
      auto read = [&](hid_t mem, void* buf) { return H5Dread(object.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); };
      if (read_numeric(type.get(), space.get(), read, full, item)) items[full] = std::move(item);
    }
  }
}

std::map<std::string, Item> read_file(const std::string& path) {
  // File::open names the file when it is missing or not HDF5.
  idem::h5::File file = idem::h5::File::open(path);
  std::map<std::string, Item> items;
  try {
    read_group(file.root().id(), "/", items);
  } catch (const Failure& e) {
    throw Failure(path + ":" + e.what());
  }
  return items;
}

struct Comparison {
  bool pass = true;
  double max_abs = 0;
  double max_rel = 0;
  size_t differing = 0;
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

Comparison compare_values(const Item& run, const Item& ref, const Tolerance& tol) {
  Comparison c;
  const size_t n = run.integer ? run.whole.size() : run.real.size();
  for (size_t i = 0; i < n; ++i) {
    double a, b;
    bool identical;
    if (run.integer) {
      identical = run.whole[i] == ref.whole[i];
      a = static_cast<double>(run.whole[i]);
      b = static_cast<double>(ref.whole[i]);
    } else {
      a = run.real[i];
      b = ref.real[i];
      identical = same_bits(a, b);
    }
    if (identical) continue;
    ++c.differing;
    double d = std::fabs(a - b);
    if (std::isnan(d)) d = std::numeric_limits<double>::infinity();  // NaN against a number
    const double r = b != 0 ? d / std::fabs(b) : (d > 0 ? std::numeric_limits<double>::infinity() : 0.0);
    c.max_abs = std::max(c.max_abs, d);
    c.max_rel = std::max(c.max_rel, r);
    const bool within = tol.any() && std::isfinite(d) && (d <= tol.abs || d <= tol.rel * std::fabs(b));
    if (!within) c.pass = false;
  }
  return c;
}

void add_tolerance(std::vector<std::pair<Pattern, Tolerance>>& list, const std::string& pattern, const Tolerance& t,
                   const std::string& where) {
  if (pattern.empty()) throw std::invalid_argument(where + ": empty pattern");
  if (!(t.abs >= 0) || !(t.rel >= 0)) throw std::invalid_argument(where + ": tolerances must be >= 0");
  for (auto& e : list)
    if (e.first.text == pattern) {
      e.second = t;
      return;
    }
  list.push_back({Pattern{pattern}, t});
}

double parse_number(const std::string& s, const std::string& where) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size()) throw std::invalid_argument(where + ": '" + s + "' is not a number");
  return v;
}

// PATTERN=ABS[,REL]
void parse_tolerance_flag(const std::string& spec, std::vector<std::pair<Pattern, Tolerance>>& list) {
  const std::string where = "--tolerance " + spec;
  const size_t eq = spec.rfind('=');
  if (eq == std::string::npos) throw std::invalid_argument(where + ": expected PATTERN=ABS[,REL]");
  const std::string values = spec.substr(eq + 1);
  const size_t comma = values.find(',');
  Tolerance t;
  t.abs = parse_number(values.substr(0, comma), where);
  if (comma != std::string::npos) t.rel = parse_number(values.substr(comma + 1), where);
  add_tolerance(list, spec.substr(0, eq), t, where);
}

// Lines "PATTERN ABS [REL] [# reason]".
void read_tolerance_file(const std::string& path, std::vector<std::pair<Pattern, Tolerance>>& list) {
  std::ifstream in(path);
  if (!in) throw Failure(path + ": cannot open the tolerance file");
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string s; words >> s;) w.push_back(s);
    if (w.empty()) continue;
    const std::string where = path + ":" + std::to_string(number);
    if (w.size() < 2 || w.size() > 3) throw std::invalid_argument(where + ": expected 'PATTERN ABS [REL]'");
    Tolerance t;
    t.abs = parse_number(w[1], where);
    if (w.size() == 3) t.rel = parse_number(w[2], where);
    add_tolerance(list, w[0], t, where);
  }
}

Tolerance tolerance_for(const std::string& name, const std::vector<std::pair<Pattern, Tolerance>>& list) {
  Tolerance best;
  size_t best_rank = 0;
  bool found = false;
  for (const auto& [pattern, t] : list) {
    if (!pattern.matches(name)) continue;
    const size_t r = pattern.rank();
    if (!found || r > best_rank) {
      best = t;
      best_rank = r;
      found = true;
    }
  }
  return best;
}

const char* kUsage =
    "usage: regression_compare [options] RUN.h5 REFERENCE.h5\n"
    "Compares every numeric dataset and attribute of a run file with a reference run file (metadata\n"
    "left out: root attributes, /h5md, strings); exits 1 if any differs beyond its tolerance.\n"
    "  --tolerance PATTERN=ABS[,REL]  accept |run-ref| <= ABS or <= REL*|ref| for the items matching\n"
    "                                 PATTERN (a path, or a prefix ending in '*'); default: bit for bit\n"
    "  --tolerances FILE              the same, one 'PATTERN ABS [REL]' per line ('#' comments)\n"
    "  --ignore PATTERN               leave the matching items out\n"
    "  --no-extra                     items only in the run file fail (by default they are named and pass)\n"
    "  -h, --help                     this text\n";

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  std::vector<std::pair<Pattern, Tolerance>> tolerances;
  std::vector<Pattern> ignored;
  bool allow_extra = true;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + ": expected a value");
        return argv[++i];
      };
      if (a == "-h" || a == "--help") {
        std::fputs(kUsage, stdout);
        return 0;
      } else if (a == "--tolerance") {
        parse_tolerance_flag(value(), tolerances);
      } else if (a == "--tolerances") {
        read_tolerance_file(value(), tolerances);
      } else if (a == "--ignore") {
        ignored.push_back(Pattern{value()});
      } else if (a == "--no-extra") {
        allow_extra = false;
      } else if (!a.empty() && a[0] == '-') {
        throw std::invalid_argument("unknown option '" + a + "'");
      } else {
        files.push_back(a);
      }
    }
    if (files.size() != 2) throw std::invalid_argument("expected RUN.h5 and REFERENCE.h5");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "regression_compare: %s\n%s", e.what(), kUsage);
    return 2;
  }

  std::map<std::string, Item> run, ref;
  try {
    run = read_file(files[0]);
    ref = read_file(files[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "regression_compare: %s\n", e.what());
    return 2;
  }

  auto is_ignored = [&](const std::string& name) {
    return std::any_of(ignored.begin(), ignored.end(), [&](const Pattern& p) { return p.matches(name); });
  };
  std::printf("comparing %s with the reference %s\n", files[0].c_str(), files[1].c_str());
  size_t compared = 0, failed = 0, skipped = 0, extra = 0;
  std::vector<std::string> names;
  for (const auto& e : ref) names.push_back(e.first);
  for (const auto& e : run)
    if (!ref.count(e.first)) names.push_back(e.first);
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) {
    if (is_ignored(name)) {
      ++skipped;
      continue;
    }
    ++compared;
    const auto a = run.find(name), b = ref.find(name);
    if (a == run.end()) {
      std::printf("FAIL     %s  missing: in the reference (%s) only\n", name.c_str(),
                  shape_text(b->second.shape).c_str());
      ++failed;
      continue;
    }
    if (b == ref.end()) {
      std::printf("%s %s  extra: in the run (%s) only, not compared\n", allow_extra ? "ok      " : "FAIL    ",
                  name.c_str(), shape_text(a->second.shape).c_str());
      ++extra;
      if (!allow_extra) ++failed;
      continue;
    }
    const Item& x = a->second;
    const Item& y = b->second;
    if (x.shape != y.shape) {
      std::printf("FAIL     %s  shape %s, reference %s\n", name.c_str(), shape_text(x.shape).c_str(),
                  shape_text(y.shape).c_str());
      ++failed;
      continue;
    }
    if (x.integer != y.integer) {
      std::printf("FAIL     %s  %s, reference %s\n", name.c_str(), x.integer ? "integer" : "floating point",
                  y.integer ? "integer" : "floating point");
      ++failed;
      continue;
    }
    const Tolerance tol = tolerance_for(name, tolerances);
    const Comparison c = compare_values(x, y, tol);
    const size_t n = x.integer ? x.whole.size() : x.real.size();
    std::string tol_text;
    if (tol.any()) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "  tolerance abs %.3g rel %.3g", tol.abs, tol.rel);
      tol_text = buf;
    }
    if (c.differing == 0) {
      std::printf("ok       %s  %s  identical%s\n", name.c_str(), shape_text(x.shape).c_str(), tol_text.c_str());
    } else {
      std::printf("%s %s  %s  max abs %.3e  max rel %.3e  %zu of %zu values differ%s\n",
                  c.pass ? "ok      " : "FAIL    ", name.c_str(), shape_text(x.shape).c_str(), c.max_abs, c.max_rel,
                  c.differing, n, tol_text.c_str());
    }
    if (!c.pass) ++failed;
  }
  std::string notes;
  if (extra) notes += "; " + std::to_string(extra) + " only in the run";
  if (skipped) notes += "; " + std::to_string(skipped) + " ignored";
  std::printf("%s: %zu of %zu items fail%s\n", failed ? "FAILED" : "PASSED", failed, compared,
              notes.c_str());
  return failed ? 1 : 0;
}
