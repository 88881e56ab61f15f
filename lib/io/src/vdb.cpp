#include "idem/io/vdb.hpp"

#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Prune.h>
#include <openvdb/tools/SignedFloodFill.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"
#include "idem/io/atomic_output.hpp"

namespace idem::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* kDimsKey = "idem_dense_dims";
constexpr const char* kIdKey = "idem_grain_id";
constexpr const char* kUnitKey = "unit";
constexpr const char* kVoxelUnit = "voxel";
constexpr const char* kSpacingKey = "idem_spacing";
constexpr const char* kOriginKey = "idem_origin";

void initialize_once() {
  static std::once_flag flag;
  std::call_once(flag, [] { openvdb::initialize(); });
}

openvdb::FloatGrid::Ptr to_vdb(const DenseLevelSet& g, double half_width) {
  const auto [nx, ny, nz] = g.dims;
  if (nx < 1 || ny < 1 || nz < 1 || g.values.size() != static_cast<size_t>(nx) * ny * nz)
    throw SchemaError(cat("level set '", g.name, "': ", g.values.size(), " values for ", nx, "x", ny, "x", nz,
                          " nodes"));
  if (!(g.spacing > 0) || !std::isfinite(g.spacing))
    throw SchemaError(cat("level set '", g.name, "': spacing must be > 0, got ", g.spacing));
  // In voxel units: index space is world space up to a translation, and phi is in voxels.
  const double inv_h = 1.0 / g.spacing;
  const float background = static_cast<float>(half_width);
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(background);
  openvdb::math::Transform::Ptr xform = openvdb::math::Transform::createLinearTransform(1.0);
  xform->postTranslate(openvdb::Vec3d(g.origin[0] * inv_h, g.origin[1] * inv_h, g.origin[2] * inv_h));
  grid->setTransform(xform);
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  grid->setName(g.name);
  grid->insertMeta(kDimsKey, openvdb::Vec3IMetadata(openvdb::Vec3i(nx, ny, nz)));
  grid->insertMeta(kIdKey, openvdb::Int64Metadata(static_cast<std::int64_t>(g.grain_id)));
  grid->insertMeta(kUnitKey, openvdb::StringMetadata(kVoxelUnit));
  grid->insertMeta(kSpacingKey, openvdb::DoubleMetadata(g.spacing));
  grid->insertMeta(kOriginKey, openvdb::Vec3DMetadata(openvdb::Vec3d(g.origin[0], g.origin[1], g.origin[2])));
  auto acc = grid->getAccessor();
  size_t n = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i, ++n) {
        const float v = static_cast<float>(g.values[n] * inv_h);
        if (!std::isfinite(v))
          throw NumericalError(cat("level set '", g.name, "': value at node (", i, ", ", j, ", ", k, ") is ", g.values[n]));
        if (std::abs(v) < background) acc.setValue(openvdb::Coord(i, j, k), v);
      }
  // Inactive voxels and tiles take ±background by the sign of their neighbours (inside -).
  openvdb::tools::signedFloodFill(grid->tree(), /*threaded=*/false);
  openvdb::tools::pruneLevelSet(grid->tree(), /*threaded=*/false);
  return grid;
}

// Turns OpenVDB's exceptions into idem's typed errors.
template <class F>
auto guarded(const std::string& path, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const idem::Error&) {
    throw;
  } catch (const openvdb::Exception& e) {
    throw IoError(cat("'", path, "': ", e.what()));
  } catch (const std::bad_alloc&) {
    throw;
  }
}

openvdb::io::File open_file(const std::string& path) {
  initialize_once();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError(cat("cannot open '", path, "': no such file"));
  openvdb::io::File file(path);
  try {
    file.open(/*delayLoad=*/false);
  } catch (const openvdb::Exception& e) {
    throw IoError(cat("cannot open '", path, "': not an OpenVDB file (", e.what(), ")"));
  }
  return file;
}

DenseLevelSet to_dense(const std::string& path, const openvdb::GridBase::Ptr& base) {
  auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
  if (!grid)
    throw SchemaError(cat(path, ": grid '", base->getName(), "' holds ", base->valueType(), ", expected float"));
  const openvdb::math::Transform& xf = grid->transform();
  const openvdb::Vec3d o = xf.indexToWorld(openvdb::Vec3d(0, 0, 0));
  const openvdb::Vec3d ex = xf.indexToWorld(openvdb::Vec3d(1, 0, 0)) - o;
  const openvdb::Vec3d ey = xf.indexToWorld(openvdb::Vec3d(0, 1, 0)) - o;
  const openvdb::Vec3d ez = xf.indexToWorld(openvdb::Vec3d(0, 0, 1)) - o;
  const double hw = ex.length();  // world units per index step
  const double tol = 1e-9 * hw;
  if (!xf.isLinear() || !(hw > 0) || std::abs(ex[1]) > tol || std::abs(ex[2]) > tol || std::abs(ey[0]) > tol ||
      std::abs(ey[2]) > tol || std::abs(ez[0]) > tol || std::abs(ez[1]) > tol || std::abs(ey[1] - hw) > tol ||
      std::abs(ez[2] - hw) > tol || std::abs(ex[0] - hw) > tol)
    throw SchemaError(cat(path, ": grid '", grid->getName(),
                          "' has a transform that is not a uniform scale plus a translation"));
  // idem's files store phi in voxels (unit "voxel", the spacing in m as idem_spacing); files
  // without that metadata (older idem files, other tools) are taken to be in metres.
  auto unit = grid->getMetadata<openvdb::StringMetadata>(kUnitKey);
  const bool voxel_units = unit && unit->value() == kVoxelUnit;
  double h = hw, value_scale = 1;  // m per index step; m per stored value unit
  openvdb::Vec3d origin_m = o;     // m, world position of index (0, 0, 0)
  if (voxel_units) {
    auto sp = grid->getMetadata<openvdb::DoubleMetadata>(kSpacingKey);
    if (!sp || !(sp->value() > 0) || !std::isfinite(sp->value()))
      throw SchemaError(cat(path, ": grid '", grid->getName(), "' is in voxel units but has no valid '", kSpacingKey,
                            "' (the voxel size in m)"));
    h = sp->value();
    value_scale = h / hw;
    auto om = grid->getMetadata<openvdb::Vec3DMetadata>(kOriginKey);
    origin_m = om ? om->value() : o * value_scale;
  }
  openvdb::Coord lo(0, 0, 0), dims;
  auto meta = grid->getMetadata<openvdb::Vec3IMetadata>(kDimsKey);
  if (meta) {
    const openvdb::Vec3i d = meta->value();
    dims = openvdb::Coord(d[0], d[1], d[2]);
  } else {
    openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
    if (box.empty()) throw SchemaError(cat(path, ": grid '", grid->getName(), "' has no active voxels"));
    box.expand(1);
    lo = box.min();
    dims = box.dim();
  }
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1)
    throw SchemaError(cat(path, ": grid '", grid->getName(), "' has an empty box"));
  DenseLevelSet out;
  out.name = grid->getName();
  out.spacing = h;
  const openvdb::Vec3d wo = origin_m + h * openvdb::Vec3d(lo[0], lo[1], lo[2]);
  out.origin = {wo[0], wo[1], wo[2]};
  out.dims = {dims[0], dims[1], dims[2]};
  out.band = std::abs(grid->background()) * value_scale;
  if (auto id = grid->getMetadata<openvdb::Int64Metadata>(kIdKey)) out.grain_id = static_cast<std::uint32_t>(id->value());
  out.values.resize(static_cast<size_t>(dims[0]) * dims[1] * dims[2]);
  auto acc = grid->getConstAccessor();
  size_t n = 0;
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i)
        out.values[n++] = static_cast<float>(acc.getValue(lo.offsetBy(i, j, k)) * value_scale);
  return out;
}

}  // namespace

std::string level_set_name(std::uint32_t grain_id) { return cat("grain_", grain_id); }

struct LevelSetWriter::Impl {
  double half_width = 3;
  std::vector<openvdb::GridBase::Ptr> grids;
  std::map<std::string, std::string> metadata;
  std::unique_ptr<AtomicOutput> output;
  bool written = false;
};

LevelSetWriter::LevelSetWriter(std::string path, double half_width, std::size_t slots)
    : path_(std::move(path)), impl_(std::make_unique<Impl>()) {
  if (!(half_width > 0)) throw IoError(cat("'", path_, "': narrow-band half-width must be > 0, got ", half_width));
  initialize_once();
  impl_->half_width = half_width;
  impl_->grids.resize(slots);
}

LevelSetWriter::~LevelSetWriter() = default;

void LevelSetWriter::set(std::size_t slot, const DenseLevelSet& grid) {
  if (slot >= impl_->grids.size())
    throw Error(ExitCode::kNumerical, cat("internal error: level-set slot ", slot, " of ", impl_->grids.size()));
  impl_->grids[slot] = guarded(path_, [&] { return to_vdb(grid, impl_->half_width); });
}

void LevelSetWriter::set_metadata(const std::string& key, const std::string& value) { impl_->metadata[key] = value; }

void LevelSetWriter::write() {
  impl_->output = std::make_unique<AtomicOutput>(path_);
  const std::string temp = impl_->output->temp_path().string();
  guarded(path_, [&] {
    openvdb::GridPtrVec grids;
    for (const auto& g : impl_->grids)
      if (g) grids.push_back(g);
    openvdb::MetaMap meta;
    for (const auto& [k, v] : impl_->metadata) meta.insertMeta(k, openvdb::StringMetadata(v));
    openvdb::io::File file(temp);
    std::uint32_t compression = openvdb::io::COMPRESS_ACTIVE_MASK;
    compression |= openvdb::io::Archive::hasBloscCompression() ? openvdb::io::COMPRESS_BLOSC
                                                                 : openvdb::io::COMPRESS_ZIP;
    file.setCompression(compression);
    file.write(grids, meta);
    file.close();
    return 0;
  });
  std::error_code ec;
  if (!fs::exists(temp, ec) || fs::file_size(temp, ec) == 0)
    throw IoError(cat("cannot write '", path_, "' (disk full or folder not writable?)"));
  impl_->written = true;
}

void LevelSetWriter::commit() {
  if (!impl_->written) write();
  impl_->output->commit();
}

void write_level_sets(const std::string& path, const std::vector<DenseLevelSet>& grids, double half_width) {
  LevelSetWriter w(path, half_width, grids.size());
  for (size_t i = 0; i < grids.size(); ++i) w.set(i, grids[i]);
  w.write();
  w.commit();
}

std::vector<std::string> level_set_names(const std::string& path) {
  return guarded(path, [&] {
    openvdb::io::File file = open_file(path);
    std::vector<std::string> names;
    for (auto it = file.beginName(); it != file.endName(); ++it) names.push_back(it.gridName());
    file.close();
    return names;
  });
}

DenseLevelSet read_level_set(const std::string& path, const std::string& name) {
  return guarded(path, [&] {
    openvdb::io::File file = open_file(path);
    if (!file.hasGrid(name)) {
      std::vector<std::string> names;
      for (auto it = file.beginName(); it != file.endName(); ++it) names.push_back(it.gridName());
      throw SchemaError(cat(path, ": no grid named '", name, "'", did_you_mean(name, names)));
    }
    DenseLevelSet out = to_dense(path, file.readGrid(name));
    file.close();
    return out;
  });
}

std::vector<DenseLevelSet> read_level_sets(const std::string& path) {
  return guarded(path, [&] {
    openvdb::io::File file = open_file(path);
    std::vector<DenseLevelSet> out;
    openvdb::GridPtrVecPtr grids = file.getGrids();
    for (const auto& g : *grids) out.push_back(to_dense(path, g));
    file.close();
    return out;
  });
}

std::vector<LevelSetHeader> level_set_headers(const std::string& path) {
  return guarded(path, [&] {
    openvdb::io::File file = open_file(path);
    std::vector<LevelSetHeader> out;
    openvdb::GridPtrVecPtr grids = file.readAllGridMetadata();
    for (const auto& g : *grids) {
      LevelSetHeader h;
      h.name = g->getName();
      h.value_type = g->valueType();
      h.level_set_class = g->getGridClass() == openvdb::GRID_LEVEL_SET;
      if (auto unit = g->getMetadata<openvdb::StringMetadata>(kUnitKey)) h.unit = unit->value();
      if (auto sp = g->getMetadata<openvdb::DoubleMetadata>(kSpacingKey)) h.spacing = sp->value();
      h.has_origin = static_cast<bool>(g->getMetadata<openvdb::Vec3DMetadata>(kOriginKey));
      h.has_dense_dims = static_cast<bool>(g->getMetadata<openvdb::Vec3IMetadata>(kDimsKey));
      if (auto id = g->getMetadata<openvdb::Int64Metadata>(kIdKey)) h.grain_id = id->value();
      out.push_back(std::move(h));
    }
    file.close();
    return out;
  });
}

}  // namespace idem::io
