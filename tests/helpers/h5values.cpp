// h5values: prints what an HDF5 file holds, for the assertions of the CLI tests (tests/cli/lib.sh
// calls it as $H5VALUES), so that they read the files without Python. A test helper, not a tool.
//
//   h5values FILE DATASET               the values: one line per row of the last dimension, or
//                                       one value per line for a 1-D dataset (numbers as %.17g,
//                                       separated by spaces; text one per line)
//   h5values --at I,J,… FILE DATASET    the same for the part at that index prefix
//                                       (--at 2 is frame 2; --at 2,31,0,16 one cell's vector)
//   h5values --shape FILE DATASET       the extents, separated by spaces ("4 128 32 32")
//   h5values --attr NAME FILE [OBJECT]  an attribute of OBJECT (default: the root): text as it
//                                       is, numbers one per line
// Exit codes: 0; 1 usage; 2 a missing file, object or attribute (message on stderr).
#include <hdf5.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "idem/core/error.hpp"
#include "idem/io/h5.hpp"

namespace {

int usage() {
  std::fputs("usage: h5values [--at I,J,...] FILE DATASET | --shape FILE DATASET | --attr NAME FILE [OBJECT]\n", stderr);
  return 1;
}

void print_number(double v, bool last) { std::printf(last ? "%.17g\n" : "%.17g ", v); }

int print_dataset(const idem::h5::Group& root, const std::string& name, const std::vector<hsize_t>& at) {
  const std::vector<hsize_t> shape = root.shape(name);
  if (at.size() > shape.size()) throw idem::SchemaError(name + ": --at has more indices than the dataset has dimensions");
  for (size_t k = 0; k < at.size(); ++k)
    if (at[k] >= shape[k]) throw idem::SchemaError(name + ": --at index " + std::to_string(at[k]) + " out of range");
  idem::h5::Id ds(H5Dopen2(root.id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  idem::h5::Id type(H5Dget_type(ds.get()), H5Tclose);
  if (H5Tget_class(type.get()) == H5T_STRING) {
    for (const auto& s : root.read_strings(name)) std::printf("%s\n", s.c_str());
    return 0;
  }
  const std::vector<double> v = root.read<double>(name);
  // The selected block: offset and length in the row-major values.
  size_t begin = 0, length = v.size();
  for (size_t k = 0; k < at.size(); ++k) {
    length /= shape[k];
    begin += at[k] * length;
  }
  // A row is the last dimension of a dataset of rank 2 or more; a 1-D dataset is a column.
  const size_t row = shape.size() >= 2 && shape.size() > at.size() ? shape.back() : 1;
  for (size_t i = 0; i < length; ++i) print_number(v[begin + i], (i + 1) % row == 0);
  return 0;
}

int print_attribute(const idem::h5::Group& root, const std::string& name, const std::string& object) {
  try {
    std::printf("%s\n", root.attr_string(name, object).c_str());
  } catch (const idem::SchemaError&) {
    for (double x : root.attr_doubles(name, object)) print_number(x, true);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.size() >= 3 && args[0] == "--attr") {
      if (args.size() > 4) return usage();
      const idem::h5::File f = idem::h5::File::open(args[2]);
      return print_attribute(f.root(), args[1], args.size() == 4 ? args[3] : "");
    }
    if (args.size() == 3 && args[0] == "--shape") {
      const idem::h5::File f = idem::h5::File::open(args[1]);
      const std::vector<hsize_t> s = f.root().shape(args[2]);
      for (size_t k = 0; k < s.size(); ++k) std::printf(k + 1 < s.size() ? "%llu " : "%llu\n", static_cast<unsigned long long>(s[k]));
      if (s.empty()) std::printf("\n");
      return 0;
    }
    std::vector<hsize_t> at;
    if (args.size() == 4 && args[0] == "--at") {
      std::stringstream in(args[1]);
      std::string item;
      while (std::getline(in, item, ',')) at.push_back(std::strtoull(item.c_str(), nullptr, 10));
      args.erase(args.begin(), args.begin() + 2);
    }
    if (args.size() != 2) return usage();
    const idem::h5::File f = idem::h5::File::open(args[0]);
    return print_dataset(f.root(), args[1], at);
  } catch (const idem::Error& e) {
    std::fprintf(stderr, "h5values: %s\n", e.what());
    return 2;
  }
}
