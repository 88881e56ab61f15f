#include "idem/io/grains_file.hpp"

#include <filesystem>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"
#include "idem/io/schema.hpp"

namespace idem::io {

namespace {

template <class V>
void require_rows(const V& v, size_t n, const std::string& where, const char* name) {
  if (v.size() != n) throw SchemaError(cat(where, ": /grains/", name, " has ", v.size(), " rows, /grains/id has ", n));
}
template <class V>
void optional_rows(const V& v, size_t n, const std::string& where, const char* name) {
  if (!v.empty()) require_rows(v, n, where, name);
}

}  // namespace

void GrainTable::resize(size_t n) {
  id.resize(n);
  volume.resize(n);
  centroid.resize(n);
  principal_inertia.resize(n);
  orientation.resize(n);
  equivalent_diameter.resize(n);
  axes.resize(n);
  sphericity_krumbein.resize(n);
  sphericity_wadell.resize(n);
  roundness_wadell.resize(n);
  surface_area.resize(n);
  inscribed_radius.resize(n);
  voxel_count.resize(n);
  touches_edge.resize(n);
}

void GrainTable::check(const std::string& where) const {
  const size_t n = id.size();
  require_rows(volume, n, where, "volume");
  require_rows(centroid, n, where, "centroid");
  require_rows(principal_inertia, n, where, "principal_inertia");
  require_rows(orientation, n, where, "orientation");
  require_rows(equivalent_diameter, n, where, "equivalent_diameter");
  require_rows(axes, n, where, "axes");
  require_rows(sphericity_krumbein, n, where, "sphericity_krumbein");
  require_rows(sphericity_wadell, n, where, "sphericity_wadell");
  require_rows(roundness_wadell, n, where, "roundness_wadell");
  optional_rows(surface_area, n, where, "surface_area");
  optional_rows(inscribed_radius, n, where, "inscribed_radius");
  optional_rows(voxel_count, n, where, "voxel_count");
  optional_rows(touches_edge, n, where, "touches_edge");
  optional_rows(level_set_spacing, n, where, "level_set_spacing");
  optional_rows(resample_factor, n, where, "resample_factor");
  optional_rows(volume_shift, n, where, "volume_shift");
  if (skipped_voxel_count.size() != skipped_id.size() || skipped_reason.size() != skipped_id.size())
    throw SchemaError(cat(where, ": /skipped has ", skipped_id.size(), " ids, ", skipped_voxel_count.size(),
                          " voxel counts and ", skipped_reason.size(), " reasons"));
  if (node_offset.size() != n + 1)
    throw SchemaError(cat(where, ": /nodes/offset has ", node_offset.size(), " entries, expected ", n + 1));
  if (node_offset.front() != 0) throw SchemaError(cat(where, ": /nodes/offset must start at 0"));
  for (size_t i = 0; i < n; ++i)
    if (node_offset[i + 1] < node_offset[i])
      throw SchemaError(cat(where, ": /nodes/offset decreases at row ", i));
  if (node_offset.back() != node_position.size())
    throw SchemaError(cat(where, ": /nodes/offset ends at ", node_offset.back(), " but /nodes/position has ",
                          node_position.size(), " rows"));
  if (!node_normal.empty() && node_normal.size() != node_position.size())
    throw SchemaError(cat(where, ": /nodes/normal has ", node_normal.size(), " rows, /nodes/position ",
                          node_position.size()));
  if (!node_area.empty() && node_area.size() != node_position.size())
    throw SchemaError(cat(where, ": /nodes/area has ", node_area.size(), " rows, /nodes/position ",
                          node_position.size()));
}

void write_grain_table(const h5::Group& root, const GrainTable& t, const std::string& table_group,
                       const std::string& nodes_group) {
  h5::Group g = root.require_group(table_group);
  g.write("id", t.id);
  g.write("volume", t.volume, {"m^3"});
  g.write("centroid", t.centroid, {"m"});
  g.write("principal_inertia", t.principal_inertia, {"m^5"});
  g.set_attr("description", "second moments of volume about the body axes (inertia per unit density)",
             "principal_inertia");
  g.write("orientation", t.orientation, {"1"});
  g.set_attr("description", "unit quaternion (w, x, y, z) rotating the body frame into the lab frame",
             "orientation");
  g.write("equivalent_diameter", t.equivalent_diameter, {"m"});
  g.write("axes", t.axes, {"m"});
  g.set_attr("description",
             "semi-axes a >= b >= c of the ellipsoid with the same volume-normalised principal moments, "
             "along body x, y, z",
             "axes");
  g.write("sphericity_krumbein", t.sphericity_krumbein, {"1"});
  g.write("sphericity_wadell", t.sphericity_wadell, {"1"});
  g.write("roundness_wadell", t.roundness_wadell, {"1"});
  if (!t.surface_area.empty()) g.write("surface_area", t.surface_area, {"m^2"});
  if (!t.inscribed_radius.empty()) g.write("inscribed_radius", t.inscribed_radius, {"m"});
  if (!t.voxel_count.empty()) g.write("voxel_count", t.voxel_count, {"1"});
  if (!t.touches_edge.empty()) {
    g.write("touches_edge", t.touches_edge);
    g.set_attr("description", "1 where the grain reaches the scan's boundary (its shape is cut there)",
               "touches_edge");
  }
  if (!t.level_set_spacing.empty()) g.write("level_set_spacing", t.level_set_spacing, {"m"});
  if (!t.resample_factor.empty()) {
    g.write("resample_factor", t.resample_factor, {"1"});
    g.set_attr("description", "level-set voxel edge / the scan's smallest voxel edge (1: built at the scan's resolution)",
               "resample_factor");
  }
  if (!t.volume_shift.empty()) {
    g.write("volume_shift", t.volume_shift, {"m"});
    g.set_attr("description",
               "constant added to phi so that the smoothed level set encloses the grain's voxel volume "
               "(> 0 moves the surface inwards; 0 when edt_build.preserve_volume is off)",
               "volume_shift");
  }
  h5::Group nodes = root.require_group(nodes_group);
  nodes.write("offset", t.node_offset);
  nodes.write("position", t.node_position, {"m", 4});
  nodes.set_attr("description", "surface nodes (phi = 0) in the body frame; grain i owns rows offset[i] .. offset[i+1]-1",
                 "position");
  if (!t.node_normal.empty()) nodes.write("normal", t.node_normal, {"1", 4});
  if (!t.node_area.empty()) {
    nodes.write("area", t.node_area, {"m^2", 4});
    nodes.set_attr("description", "surface area represented by each node (its Voronoi share of the surface)", "area");
  }
}

h5::File create_grains_file(const std::string& path, const GrainTable& t, const h5::FileInfo& info) {
  t.check(path);
  h5::File f = h5::File::create(path);
  h5::FileInfo i = info;
  i.schema = schema::kGrains.name;
  i.schema_version = schema::kGrains.version;
  f.write_info(i);
  auto& root = f.root();
  root.set_attr("level_sets", std::filesystem::path(level_set_path(path)).filename().string());
  root.set_attr("frames",
                "lab: the scan's x, y, z (m), voxel (z, y, x) centred at ((x+1/2)dx, (y+1/2)dy, (z+1/2)dz); "
                "body: origin at the centre of mass, axes along the principal axes (x: smallest moment, "
                "longest axis a; z: largest moment); x_lab = centroid + R(orientation) x_body");
  write_grain_table(root, t, "grains", "nodes");
  h5::Group skipped = root.require_group("skipped");
  skipped.write("id", t.skipped_id);
  skipped.write("voxel_count", t.skipped_voxel_count, {"1"});
  skipped.write_strings("reason", t.skipped_reason);
  skipped.set_attr("description", "labels of labels.h5 that were not built into grains, and why");
  return f;
}

void write_grains(const std::string& path, const GrainTable& table, const h5::FileInfo& info) {
  h5::File f = create_grains_file(path, table, info);
  f.commit();
}

GrainTable read_grain_table(const h5::Group& root, const std::string& table_group, const std::string& nodes_group,
                            const std::string& where) {
  const h5::Group g = root.group(table_group);
  GrainTable t;
  t.id = g.read<std::uint32_t>("id", nullptr, 1);
  t.volume = g.read<double>("volume", nullptr, 1);
  t.centroid = g.read_rows<double, 3>("centroid");
  t.principal_inertia = g.read_rows<double, 3>("principal_inertia");
  t.orientation = g.read_rows<double, 4>("orientation");
  t.equivalent_diameter = g.read<double>("equivalent_diameter", nullptr, 1);
  t.axes = g.read_rows<double, 3>("axes");
  t.sphericity_krumbein = g.read<double>("sphericity_krumbein", nullptr, 1);
  t.sphericity_wadell = g.read<double>("sphericity_wadell", nullptr, 1);
  t.roundness_wadell = g.read<double>("roundness_wadell", nullptr, 1);
  if (g.has("surface_area")) t.surface_area = g.read<double>("surface_area", nullptr, 1);
  if (g.has("inscribed_radius")) t.inscribed_radius = g.read<double>("inscribed_radius", nullptr, 1);
  if (g.has("voxel_count")) t.voxel_count = g.read<std::uint64_t>("voxel_count", nullptr, 1);
  if (g.has("touches_edge")) t.touches_edge = g.read<std::uint8_t>("touches_edge", nullptr, 1);
  if (g.has("level_set_spacing")) t.level_set_spacing = g.read<double>("level_set_spacing", nullptr, 1);
  if (g.has("resample_factor")) t.resample_factor = g.read<double>("resample_factor", nullptr, 1);
  if (g.has("volume_shift")) t.volume_shift = g.read<double>("volume_shift", nullptr, 1);
  const h5::Group nodes = root.group(nodes_group);
  t.node_offset = nodes.read<std::uint64_t>("offset", nullptr, 1);
  t.node_position = nodes.read_rows<double, 3>("position");
  if (nodes.has("normal")) t.node_normal = nodes.read_rows<double, 3>("normal");
  if (nodes.has("area")) t.node_area = nodes.read<double>("area", nullptr, 1);
  if (t.node_offset.empty()) throw SchemaError(cat(where, ": /", nodes_group, "/offset is empty (expected n+1 entries)"));
  t.check(where);
  return t;
}

GrainTable read_grains(const std::string& path, h5::FileInfo* info) {
  h5::File f = h5::File::open(path, schema::kGrains.name, schema::kGrains.major);
  const h5::Group& root = f.root();
  if (info) *info = f.read_info();
  GrainTable t = read_grain_table(root, "grains", "nodes", path);
  if (root.has("skipped")) {
    const h5::Group sk = root.group("skipped");
    t.skipped_id = sk.read<std::uint32_t>("id", nullptr, 1);
    t.skipped_voxel_count = sk.read<std::uint64_t>("voxel_count", nullptr, 1);
    t.skipped_reason = sk.read_strings("reason");
  }
  t.check(path);
  return t;
}

std::string level_set_path(const std::string& grains_path) {
  std::filesystem::path p(grains_path);
  p.replace_extension(".vdb");
  return p.string();
}

}  // namespace idem::io
