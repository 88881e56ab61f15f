// assemblies/Mxx.h5 (schema idem/assembly, docs/file-formats.md): one member of the M01–M20
// morphology series of the collapse column.
//
//   /shapes/…            the shapes, with the columns of grains.h5's /grains/… (volume, centroid,
//                        principal_inertia, orientation, axes, sphericities, roundness, …)
//   /shapes/nodes/…      their surface nodes (offset, position, area), body frame
//   Mxx.vdb (beside)     their level sets, one grid "grain_<row+1>" per shape, body frame
//   /grains/{shape, position, orientation, velocity, angular_velocity}
//                        grain i is the same grain in every member of a series
//   /walls/{point, normal, velocity, release_time, name}
//   /material/{density, friction, normal_stiffness, shear_stiffness, global_damping}
//   root attrs: morphology (1–20), mean_sphericity (Krumbein), mean_sphericity_wadell,
//               mean_roundness, blend (0 = as imaged … 1 = spheres), source (grains.h5)
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "idem/io/grains_file.hpp"
#include "idem/io/h5.hpp"
#include "idem/io/vdb.hpp"

namespace idem::io {

struct AssemblyWall {
  std::string name;
  std::array<double, 3> point{0, 0, 0};     // m
  std::array<double, 3> normal{0, 0, 1};    // unit, towards the grains
  std::array<double, 3> velocity{0, 0, 0};  // m/s
  double release_time = -1;                 // s; < 0: never released (a permanent wall)
};

struct AssemblyMaterial {
  double density = 2500;          // kg/m³
  double friction = 0.5;          // μ
  double normal_stiffness = 2000; // N/m per contact node
  double shear_stiffness = 800;   // N/m per contact node
  double global_damping = 20;     // 1/s
};

struct Assembly {
  GrainTable shapes;                          // one row per shape (nodes included)
  std::vector<DenseLevelSet> level_sets;      // one per shape, same order
  std::vector<std::int64_t> grain_shape;      // per grain: row in shapes
  std::vector<std::array<double, 3>> position;          // m, centre of mass
  std::vector<std::array<double, 4>> orientation;       // w, x, y, z: body -> lab
  std::vector<std::array<double, 3>> velocity;          // m/s
  std::vector<std::array<double, 3>> angular_velocity;  // rad/s
  std::vector<AssemblyWall> walls;
  AssemblyMaterial material;
  int morphology = 1;
  double blend = 0;
  double mean_sphericity = 0;         // Krumbein
  double mean_sphericity_wadell = 0;
  double mean_roundness = 0;
  std::string source;                 // the grains.h5 the shapes came from
};

// Writes Mxx.h5 and Mxx.vdb (level sets, narrow band of `half_width` nodes) atomically: neither
// appears under its final name unless both are complete.
void write_assembly(const std::string& path, const Assembly& assembly, const h5::FileInfo& info,
                    double half_width = 3.0);

// Reads an assembly and its level sets. IoError / SchemaError (exit 2) on a missing or wrong file.
Assembly read_assembly(const std::string& path);

}  // namespace idem::io
