#include "idem/io/labels_file.hpp"

#include <algorithm>
#include <map>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"
#include "idem/io/schema.hpp"

namespace idem::io {

void count_labels(LabelVolume& v) {
  std::map<std::uint32_t, std::uint64_t> counts;
  std::uint32_t last = 0;
  std::uint64_t run = 0;
  for (std::uint32_t l : v.labels.storage()) {
    if (l == last) {
      ++run;
      continue;
    }
    if (last) counts[last] += run;
    last = l;
    run = 1;
  }
  if (last) counts[last] += run;
  v.ids.clear();
  v.voxel_counts.clear();
  for (auto& [id, n] : counts) {
    v.ids.push_back(id);
    v.voxel_counts.push_back(n);
  }
}

void write_labels(const std::string& path, const LabelVolume& v, const h5::FileInfo& info,
                  const std::function<void(h5::Group&)>& extra) {
  h5::File f = h5::File::create(path);
  h5::FileInfo i = info;
  i.schema = schema::kLabels.name;
  i.schema_version = schema::kLabels.version;
  f.write_info(i);
  auto& root = f.root();
  const auto s = v.labels.shape();
  h5::DatasetOptions opts;
  opts.compression = 4;
  opts.chunk = {std::min<hsize_t>(s[0], 32), std::min<hsize_t>(s[1], 64), std::min<hsize_t>(s[2], 64)};
  root.write("labels", v.labels.data(), {s[0], s[1], s[2]}, opts);
  root.set_attr("voxel_size", v.voxel_size, "labels");
  root.set_attr("voxel_size_zyx", std::vector<double>(v.voxel_size_zyx.begin(), v.voxel_size_zyx.end()), "labels");
  root.set_attr("unit", "1", "labels");
  root.set_attr("voxel_size", v.voxel_size);
  h5::Group g = root.create_group("grains");
  g.write("id", v.ids);
  g.write("voxel_count", v.voxel_counts);
  if (extra) extra(root);
  f.commit();
}

LabelVolume read_labels(const std::string& path) {
  h5::File f = h5::File::open(path, schema::kLabels.name, schema::kLabels.major);
  const auto& root = f.root();
  LabelVolume v;
  std::vector<hsize_t> s;
  auto data = root.read<std::uint32_t>("labels", &s, 3);
  v.labels = Array3<std::uint32_t>(s[0], s[1], s[2]);
  v.labels.storage() = std::move(data);
  if (root.has_attr("voxel_size", "labels"))
    v.voxel_size = root.attr_double("voxel_size", "labels");
  else if (root.has_attr("voxel_size"))
    v.voxel_size = root.attr_double("voxel_size");
  else
    throw SchemaError(cat(path, ": /labels has no voxel_size attribute"));
  if (!(v.voxel_size > 0)) throw SchemaError(cat(path, ": voxel_size must be > 0, got ", v.voxel_size));
  v.voxel_size_zyx = {v.voxel_size, v.voxel_size, v.voxel_size};
  if (root.has_attr("voxel_size_zyx", "labels")) {
    auto z = root.attr_doubles("voxel_size_zyx", "labels");
    if (z.size() == 3 && z[0] > 0 && z[1] > 0 && z[2] > 0) v.voxel_size_zyx = {z[0], z[1], z[2]};
  }
  v.ids = root.read<std::uint32_t>("grains/id");
  v.voxel_counts = root.read<std::uint64_t>("grains/voxel_count");
  if (v.ids.size() != v.voxel_counts.size())
    throw SchemaError(cat(path, ": /grains/id has ", v.ids.size(), " rows but /grains/voxel_count has ",
                          v.voxel_counts.size()));
  return v;
}

}  // namespace idem::io
