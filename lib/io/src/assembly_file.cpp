#include "idem/io/assembly_file.hpp"

#include <filesystem>
#include <map>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"
#include "idem/io/schema.hpp"

namespace idem::io {

void write_assembly(const std::string& path, const Assembly& a, const h5::FileInfo& info, double half_width) {
  const size_t ns = a.shapes.size(), ng = a.grain_shape.size();
  a.shapes.check(path);
  if (a.level_sets.size() != ns)
    throw SchemaError(cat(path, ": ", a.level_sets.size(), " level sets for ", ns, " shapes"));
  if (a.position.size() != ng || a.orientation.size() != ng || a.velocity.size() != ng || a.angular_velocity.size() != ng)
    throw SchemaError(cat(path, ": grain columns disagree on the grain count"));
  for (auto s : a.grain_shape)
    if (s < 0 || static_cast<size_t>(s) >= ns) throw SchemaError(cat(path, ": a grain refers to shape ", s, " of ", ns));
  // The level sets first, uncommitted, then the HDF5 file; both renamed at the end.
  LevelSetWriter vdb(level_set_path(path), half_width, ns);
  for (size_t s = 0; s < ns; ++s) vdb.set(s, a.level_sets[s]);
  vdb.set_metadata("idem_schema", schema::kAssembly.name);
  vdb.set_metadata("creator", info.creator);
  vdb.write();

  h5::File f = h5::File::create(path);
  h5::FileInfo i = info;
  i.schema = schema::kAssembly.name;
  i.schema_version = schema::kAssembly.version;
  f.write_info(i);
  auto& root = f.root();
  root.set_attr("morphology", static_cast<long>(a.morphology));
  root.set_attr("blend", a.blend);
  root.set_attr("mean_sphericity", a.mean_sphericity);
  root.set_attr("mean_sphericity_wadell", a.mean_sphericity_wadell);
  root.set_attr("mean_roundness", a.mean_roundness);
  root.set_attr("source", a.source);
  root.set_attr("level_sets", std::filesystem::path(level_set_path(path)).filename().string());
  write_grain_table(root, a.shapes, "shapes", "shapes/nodes");
  h5::Group g = root.create_group("grains");
  g.write("shape", a.grain_shape);
  g.write("position", a.position, {"m"});
  g.write("orientation", a.orientation, {"1"});
  g.set_attr("description", "unit quaternion (w, x, y, z): body (principal) frame of the shape -> lab", "orientation");
  g.write("velocity", a.velocity, {"m/s"});
  g.write("angular_velocity", a.angular_velocity, {"rad/s"});
  h5::Group w = root.create_group("walls");
  std::vector<std::array<double, 3>> point, normal, vel;
  std::vector<double> release;
  std::vector<std::string> names;
  for (const auto& wall : a.walls) {
    point.push_back(wall.point);
    normal.push_back(wall.normal);
    vel.push_back(wall.velocity);
    release.push_back(wall.release_time);
    names.push_back(wall.name);
  }
  w.write("point", point, {"m"});
  w.write("normal", normal, {"1"});
  w.write("velocity", vel, {"m/s"});
  w.write("release_time", release, {"s"});
  w.set_attr("description", "time at which the wall is removed (a gate); negative: never", "release_time");
  w.set_attr("names", names);
  h5::Group m = root.create_group("material");
  auto put = [&](const char* name, double v, const char* unit) { m.write(name, std::vector<double>{v}, {unit}); };
  put("density", a.material.density, "kg/m^3");
  put("friction", a.material.friction, "1");
  put("normal_stiffness", a.material.normal_stiffness, "N/m");
  put("shear_stiffness", a.material.shear_stiffness, "N/m");
  put("global_damping", a.material.global_damping, "1/s");
  vdb.commit();
  try {
    f.commit();
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(level_set_path(path), ec);
    throw;
  }
}

Assembly read_assembly(const std::string& path) {
  h5::File f = h5::File::open(path, schema::kAssembly.name, schema::kAssembly.major);
  const auto& root = f.root();
  Assembly a;
  a.shapes = read_grain_table(root, "shapes", "shapes/nodes", path);
  a.morphology = static_cast<int>(root.attr_double("morphology"));
  a.blend = root.has_attr("blend") ? root.attr_double("blend") : 0.0;
  a.mean_sphericity = root.attr_double("mean_sphericity");
  a.mean_roundness = root.attr_double("mean_roundness");
  if (root.has_attr("mean_sphericity_wadell")) a.mean_sphericity_wadell = root.attr_double("mean_sphericity_wadell");
  if (root.has_attr("source")) a.source = root.attr_string("source");
  const h5::Group g = root.group("grains");
  a.grain_shape = g.read<std::int64_t>("shape", nullptr, 1);
  a.position = g.read_rows<double, 3>("position");
  a.orientation = g.read_rows<double, 4>("orientation");
  a.velocity = g.read_rows<double, 3>("velocity");
  a.angular_velocity = g.read_rows<double, 3>("angular_velocity");
  const size_t ng = a.grain_shape.size();
  if (a.position.size() != ng || a.orientation.size() != ng || a.velocity.size() != ng || a.angular_velocity.size() != ng)
    throw SchemaError(cat(path, ": /grains columns disagree on the grain count"));
  for (auto s : a.grain_shape)
    if (s < 0 || static_cast<size_t>(s) >= a.shapes.size())
      throw SchemaError(cat(path, ": /grains/shape refers to shape ", s, " but there are ", a.shapes.size()));
  const h5::Group w = root.group("walls");
  auto point = w.read_rows<double, 3>("point");
  auto normal = w.read_rows<double, 3>("normal");
  auto vel = w.read_rows<double, 3>("velocity");
  auto release = w.read<double>("release_time", nullptr, 1);
  if (normal.size() != point.size() || vel.size() != point.size() || release.size() != point.size())
    throw SchemaError(cat(path, ": /walls columns disagree on the wall count"));
  // Names: the `names` attribute assemble-column writes (floor, back, side_y0, side_y1, gate).
  std::vector<std::string> names;
  if (w.has_attr("names")) names = w.attr_strings("names");
  if (!names.empty() && names.size() != point.size())
    throw SchemaError(cat(path, ": /walls attribute 'names' has ", names.size(), " names for ", point.size(), " walls"));
  for (size_t k = 0; k < point.size(); ++k)
    a.walls.push_back({names.empty() ? cat("wall ", k) : names[k], point[k], normal[k], vel[k], release[k]});
  const h5::Group m = root.group("material");
  auto get = [&](const char* name) {
    auto v = m.read<double>(name);
    if (v.size() != 1) throw SchemaError(cat(path, ": /material/", name, " must hold one value"));
    return v[0];
  };
  a.material.density = get("density");
  a.material.friction = get("friction");
  a.material.normal_stiffness = get("normal_stiffness");
  a.material.shear_stiffness = get("shear_stiffness");
  a.material.global_damping = get("global_damping");
  // Level sets: grid "grain_<row+1>" for shape row.
  std::vector<DenseLevelSet> grids = read_level_sets(level_set_path(path));
  std::map<std::string, size_t> by_name;
  for (size_t k = 0; k < grids.size(); ++k) by_name[grids[k].name] = k;
  for (size_t s = 0; s < a.shapes.size(); ++s) {
    const std::string name = level_set_name(static_cast<std::uint32_t>(s + 1));
    auto it = by_name.find(name);
    if (it == by_name.end())
      throw SchemaError(cat(level_set_path(path), ": no level set '", name, "' for shape ", s, " of ", path));
    a.level_sets.push_back(std::move(grids[it->second]));
  }
  return a;
}

}  // namespace idem::io
