// grains.h5 (schema idem/grains, docs/file-formats.md): one row per grain with its mass
// properties and shape metrics, and its surface nodes in the body frame. The level sets
// themselves are in grains.vdb beside it (same stem; idem/io/vdb.hpp), one grid per grain named
// grain_<id>.
//
// Frames. The lab frame is the scan's: x, y, z in metres, the centre of voxel (z, y, x) of
// labels.h5 at ((x + ½)·dx, (y + ½)·dy, (z + ½)·dz). The body frame of a grain has its origin at
// the centre of mass and its axes along the principal axes, sorted so that body x carries the
// smallest principal moment (the longest axis a), body z the largest (the shortest axis c);
// x_lab = centroid + R(orientation)·x_body.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "idem/io/h5.hpp"

namespace idem::io {

struct GrainTable {
  // Per grain (rows).
  std::vector<std::uint32_t> id;                          // label in labels.h5
  std::vector<double> volume;                             // m³
  std::vector<std::array<double, 3>> centroid;            // m, lab frame
  std::vector<std::array<double, 3>> principal_inertia;   // m⁵ (per unit density), about body x, y, z; ascending
  std::vector<std::array<double, 4>> orientation;         // unit quaternion w, x, y, z (body -> lab)
  std::vector<double> equivalent_diameter;                // m, (6V/π)^(1/3)
  std::vector<std::array<double, 3>> axes;                // m, semi-axes a ≥ b ≥ c of the equivalent ellipsoid
  std::vector<double> sphericity_krumbein;                // (bc/a²)^(1/3)
  std::vector<double> sphericity_wadell;                  // π^(1/3)(6V)^(2/3)/A
  std::vector<double> roundness_wadell;                   // mean corner radius / inscribed radius, ≤ 1
  std::vector<double> surface_area;                       // m²
  std::vector<double> inscribed_radius;                   // m, radius of the largest inscribed sphere
  std::vector<std::uint64_t> voxel_count;                 // voxels of the label
  std::vector<std::uint8_t> touches_edge;                 // 1 if the grain is cut by the scan's boundary
  std::vector<double> level_set_spacing;                  // m, node spacing of the grain's level set
  std::vector<double> resample_factor;                    // level-set voxel / scan voxel (1: built at the scan's)
  std::vector<double> volume_shift;                       // m, constant added to φ to keep the voxel volume
  // Surface nodes, body frame: grain i owns rows node_offset[i] .. node_offset[i+1]-1.
  std::vector<std::uint64_t> node_offset;                 // size rows + 1
  std::vector<std::array<double, 3>> node_position;       // m
  std::vector<std::array<double, 3>> node_normal;         // outward unit normal
  std::vector<double> node_area;                          // m², the surface share of each node

  // Labels that were not built (grains.h5 /skipped): the size rules' rejects and the grains
  // whose build failed, with a short reason each.
  std::vector<std::uint32_t> skipped_id;
  std::vector<std::uint64_t> skipped_voxel_count;
  std::vector<std::string> skipped_reason;

  std::size_t size() const { return id.size(); }
  // Resizes every per-grain column to n rows (nodes are left alone).
  void resize(std::size_t n);
  // SchemaError naming `where` unless every column has size() rows and the nodes are consistent.
  void check(const std::string& where) const;
};

// Writes the per-grain columns into `table_group` and the nodes into `nodes_group` of `root`
// (grains.h5 uses "grains" and "nodes"; an assembly "shapes" and "shapes/nodes").
void write_grain_table(const h5::Group& root, const GrainTable& table, const std::string& table_group,
                       const std::string& nodes_group);
// Reads them back (SchemaError naming `where` on missing or inconsistent data).
GrainTable read_grain_table(const h5::Group& root, const std::string& table_group, const std::string& nodes_group,
                            const std::string& where);

// Writes grains.h5 under a temporary name and returns it uncommitted: call commit() on the
// result to give it its final name (so that grains.h5 and grains.vdb can be committed together).
// `info.schema` and `info.schema_version` are set to idem/grains.
h5::File create_grains_file(const std::string& path, const GrainTable& table, const h5::FileInfo& info);

// Writes and commits grains.h5.
void write_grains(const std::string& path, const GrainTable& table, const h5::FileInfo& info);

// Reads grains.h5. IoError (missing, not HDF5) or SchemaError (wrong schema or version, missing or
// inconsistent datasets), both exit 2. Columns beyond the contract (surface_area, node_normal, …)
// are read when present and left empty otherwise.
GrainTable read_grains(const std::string& path, h5::FileInfo* info = nullptr);

// The level-set file that belongs to a grains.h5: the same path with extension .vdb.
std::string level_set_path(const std::string& grains_path);

}  // namespace idem::io
