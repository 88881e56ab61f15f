// Grain shapes to and from files: levelset::Grid <-> io::DenseLevelSet (grains.vdb), and whole
// GrainShapes read back from grains.h5 + grains.vdb for the DEM (the scene's `{type: grain,
// file: grains.h5, id: 17}` and assemble-column).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "idem/io/grains_file.hpp"
#include "idem/io/vdb.hpp"
#include "idem/levelset/grain_shape.hpp"

namespace idem::levelset {

io::DenseLevelSet to_dense(const Grid& grid, std::uint32_t grain_id);
// The band of the dense level set becomes the grid's band (values beyond it are ±band).
Grid to_grid(const io::DenseLevelSet& dense);

// Appends `shape` as a row of `table` with id `id`: the contract's columns, surface_area,
// inscribed_radius and the nodes (positions, normals, areas). voxel_count and touches_edge are
// left to the caller.
void append_row(io::GrainTable& table, const GrainShape& shape, std::uint32_t id);

// Row `row` of a grain table as a GrainShape (level set not filled in).
GrainShape shape_from_row(const io::GrainTable& table, std::size_t row);

// Every grain of grains.h5 with its level set from the .vdb beside it. IoError / SchemaError
// (exit 2) on a missing file, a wrong schema or a grain without its grid.
std::vector<GrainShape> load_grain_shapes(const std::string& grains_h5);
// One grain by id; SchemaError if the file has no such grain.
GrainShape load_grain_shape(const std::string& grains_h5, std::uint32_t id);

}  // namespace idem::levelset
