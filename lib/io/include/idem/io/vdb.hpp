// grains.vdb: the grains' level sets as OpenVDB narrow-band FloatGrids (docs/file-formats.md).
//
// One grid per grain, named "grain_<id>", class GRID_LEVEL_SET, negative inside. The file works
// in OpenVDB's own units, voxels: each grid's transform is a unit scale plus a translation (index
// (i, j, k) at world position origin/spacing + (i, j, k)), its values are φ in voxels, and its
// metadata give the physical scale: "unit" = "voxel", "idem_spacing" (double, m per voxel) and
// "idem_origin" (Vec3d, m, the body-frame position of index (0, 0, 0)). The body (principal)
// frame in metres is therefore world × idem_spacing. (A transform in metres would fail for voxels
// below about 14 µm: OpenVDB refuses scale maps whose determinant is below its tolerance.)
// Grids without "unit" = "voxel" (older idem files, other tools' files) are read as metres.
// Only the narrow band |φ| < half-width is stored (active voxels); inactive values are
// ±background (= the half-width, voxels) after a signed flood fill, so the sign stays right
// everywhere. The dense box the grid came from is kept as metadata ("idem_dense_dims"), so that
// reading gives back the same nodes. DenseLevelSet, in memory, is in metres.
//
// This header is plain data: OpenVDB's own headers stay in vdb.cpp. levelset::Grid converts from
// and to DenseLevelSet (idem/levelset/grain_io.hpp). openvdb::initialize() is called once, on
// first use.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace idem::io {

// A level set on a dense, axis-aligned grid of nodes.
struct DenseLevelSet {
  std::string name;                     // grid name, "grain_17"
  std::array<double, 3> origin{0, 0, 0};  // m, position of node (0, 0, 0) (x, y, z)
  double spacing = 0;                   // m, node spacing (isotropic)
  std::array<int, 3> dims{0, 0, 0};     // nodes along x, y, z
  std::vector<float> values;            // φ (m), [z][y][x], x fastest
  // Half-width of the band where values are true distances (m); outside it they are clamped to
  // ±band. Set on reading; ignored on writing (the writer's half-width decides).
  double band = 0;
  std::uint32_t grain_id = 0;           // stored as metadata "idem_grain_id"
};

// The grid name of a grain: "grain_<id>".
std::string level_set_name(std::uint32_t grain_id);

// Collects narrow-band grids and writes them to one .vdb file atomically. add() converts a
// dense level set to a sparse narrow band at once (so the dense copy can be dropped); it is
// thread-safe when each call uses its own slot. write() writes the grids, in slot order, under a
// temporary name; commit() renames it to the final path. Without commit() nothing is left.
class LevelSetWriter {
 public:
  // `half_width`: narrow-band half-width in nodes (> 0). `slots`: how many grids will be added.
  LevelSetWriter(std::string path, double half_width, std::size_t slots);
  ~LevelSetWriter();
  LevelSetWriter(const LevelSetWriter&) = delete;
  LevelSetWriter& operator=(const LevelSetWriter&) = delete;

  // Converts `grid` (values in m) and keeps it in `slot`. SchemaError on inconsistent sizes.
  void set(std::size_t slot, const DenseLevelSet& grid);
  // File-level metadata (text), e.g. creator, schema; written by write().
  void set_metadata(const std::string& key, const std::string& value);
  // Writes every filled slot to the temporary file (empty slots are skipped). IoError on failure.
  void write();
  // Renames the temporary to the final name. IoError on failure.
  void commit();
  const std::string& path() const { return path_; }

 private:
  struct Impl;
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

// Writes `grids` to `path` atomically (convenience over LevelSetWriter).
void write_level_sets(const std::string& path, const std::vector<DenseLevelSet>& grids, double half_width);

// Names of the grids in a .vdb file, in file order. IoError if missing or not a VDB file.
std::vector<std::string> level_set_names(const std::string& path);

// Reads one grid back into dense form over its stored box (or, for grids without idem metadata,
// the bounding box of the active voxels grown by one node). IoError / SchemaError (exit 2) when
// the file or grid is missing, the grid is not a float grid, or its transform is not a uniform
// scale plus translation.
DenseLevelSet read_level_set(const std::string& path, const std::string& name);

// All grids of a file, in file order.
std::vector<DenseLevelSet> read_level_sets(const std::string& path);

// What a .vdb file says about each of its grids, from the grid metadata alone (no voxel is
// read), for checking a file against its contract (contracts.hpp).
struct LevelSetHeader {
  std::string name;               // "grain_17"
  std::string value_type;         // OpenVDB's name of the value type: "float" for idem's grids
  bool level_set_class = false;   // grid class GRID_LEVEL_SET
  std::string unit;               // metadata "unit": "voxel" for idem's grids, "" when absent
  double spacing = 0;             // m, metadata "idem_spacing"; 0 when absent
  bool has_origin = false;        // metadata "idem_origin" (Vec3d, m) present
  bool has_dense_dims = false;    // metadata "idem_dense_dims" (Vec3i) present
  std::int64_t grain_id = -1;     // metadata "idem_grain_id"; -1 when absent
};
// In file order. IoError if the file is missing or not a VDB file.
std::vector<LevelSetHeader> level_set_headers(const std::string& path);

}  // namespace idem::io
