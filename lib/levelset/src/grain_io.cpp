#include "idem/levelset/grain_io.hpp"

#include <algorithm>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"

namespace idem::levelset {

io::DenseLevelSet to_dense(const Grid& grid, std::uint32_t grain_id) {
  io::DenseLevelSet d;
  d.name = io::level_set_name(grain_id);
  d.grain_id = grain_id;
  d.origin = {grid.origin().x(), grid.origin().y(), grid.origin().z()};
  d.spacing = grid.spacing();
  d.dims = grid.dims();
  d.values = grid.values();
  d.band = grid.band();
  return d;
}

Grid to_grid(const io::DenseLevelSet& d) {
  return Grid(Eigen::Vector3d(d.origin[0], d.origin[1], d.origin[2]), d.spacing, d.dims, d.values, d.band);
}

void append_row(io::GrainTable& t, const GrainShape& s, std::uint32_t id) {
  if (t.node_offset.empty()) t.node_offset.push_back(0);
  t.id.push_back(id);
  t.volume.push_back(s.volume);
  t.centroid.push_back({s.centroid.x(), s.centroid.y(), s.centroid.z()});
  t.principal_inertia.push_back({s.principal_inertia.x(), s.principal_inertia.y(), s.principal_inertia.z()});
  t.orientation.push_back({s.orientation.w(), s.orientation.x(), s.orientation.y(), s.orientation.z()});
  t.equivalent_diameter.push_back(s.equivalent_diameter);
  t.axes.push_back({s.axes.x(), s.axes.y(), s.axes.z()});
  t.sphericity_krumbein.push_back(s.morphology.sphericity_krumbein);
  t.sphericity_wadell.push_back(s.morphology.sphericity_wadell);
  t.roundness_wadell.push_back(s.morphology.roundness_wadell);
  t.surface_area.push_back(s.morphology.surface_area);
  t.inscribed_radius.push_back(s.morphology.inscribed_radius);
  for (size_t n = 0; n < s.nodes.position.size(); ++n) {
    const auto& p = s.nodes.position[n];
    t.node_position.push_back({p.x(), p.y(), p.z()});
    if (n < s.nodes.normal.size()) {
      const auto& q = s.nodes.normal[n];
      t.node_normal.push_back({q.x(), q.y(), q.z()});
    }
    if (n < s.nodes.area.size()) t.node_area.push_back(s.nodes.area[n]);
  }
  t.node_offset.push_back(t.node_position.size());
}

GrainShape shape_from_row(const io::GrainTable& t, size_t r) {
  GrainShape s;
  s.volume = t.volume[r];
  s.centroid = Eigen::Vector3d(t.centroid[r][0], t.centroid[r][1], t.centroid[r][2]);
  s.principal_inertia = Eigen::Vector3d(t.principal_inertia[r][0], t.principal_inertia[r][1], t.principal_inertia[r][2]);
  const auto& q = t.orientation[r];
  s.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  s.axes = Eigen::Vector3d(t.axes[r][0], t.axes[r][1], t.axes[r][2]);
  s.equivalent_diameter = t.equivalent_diameter[r];
  s.morphology.sphericity_krumbein = t.sphericity_krumbein[r];
  s.morphology.sphericity_wadell = t.sphericity_wadell[r];
  s.morphology.roundness_wadell = t.roundness_wadell[r];
  if (!t.surface_area.empty()) s.morphology.surface_area = t.surface_area[r];
  if (!t.inscribed_radius.empty()) s.morphology.inscribed_radius = t.inscribed_radius[r];
  for (auto n = t.node_offset[r]; n < t.node_offset[r + 1]; ++n) {
    const auto& p = t.node_position[n];
    s.nodes.position.emplace_back(p[0], p[1], p[2]);
    if (!t.node_normal.empty()) s.nodes.normal.emplace_back(t.node_normal[n][0], t.node_normal[n][1], t.node_normal[n][2]);
    if (!t.node_area.empty()) s.nodes.area.push_back(t.node_area[n]);
  }
  return s;
}

std::vector<GrainShape> load_grain_shapes(const std::string& path) {
  const io::GrainTable t = io::read_grains(path);
  const std::string vdb = io::level_set_path(path);
  std::vector<io::DenseLevelSet> grids = io::read_level_sets(vdb);
  std::vector<GrainShape> out;
  out.reserve(t.size());
  for (size_t r = 0; r < t.size(); ++r) {
    const std::string name = io::level_set_name(t.id[r]);
    auto it = std::find_if(grids.begin(), grids.end(), [&](const io::DenseLevelSet& g) { return g.name == name; });
    if (it == grids.end()) throw SchemaError(cat(vdb, ": no grid '", name, "' for grain ", t.id[r], " of ", path));
    GrainShape s = shape_from_row(t, r);
    s.phi = to_grid(*it);
    out.push_back(std::move(s));
  }
  return out;
}

GrainShape load_grain_shape(const std::string& path, std::uint32_t id) {
  const io::GrainTable t = io::read_grains(path);
  const auto it = std::find(t.id.begin(), t.id.end(), id);
  if (it == t.id.end()) throw SchemaError(cat(path, ": no grain with id ", id));
  GrainShape s = shape_from_row(t, static_cast<size_t>(it - t.id.begin()));
  s.phi = to_grid(io::read_level_set(io::level_set_path(path), io::level_set_name(id)));
  return s;
}

}  // namespace idem::levelset
