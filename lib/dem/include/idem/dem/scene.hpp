// The DEM part of a YAML scene (docs/file-formats.md, "YAML scenes"): gravity, material, shapes, grains and
// walls. (The `fluid` section belongs to lib/cfd.) Shapes become level sets with surface nodes
// through the same pipeline as CT grains (levelset::make_sphere/…/build_shape), or are read
// from grains.h5 + grains.vdb.
//
//   scene:
//     gravity: [0, 0, -9.81]
//     material: {density: 2500, friction: 0.5, normal_stiffness: 2000, shear_stiffness: 800,
//                global_damping: 20}
//     shapes:
//       ball:  {type: sphere, radius: 0.425e-3}
//       egg:   {type: ellipsoid, semi_axes: [0.6e-3, 0.4e-3, 0.3e-3]}
//       brick: {type: box, half_extents: [0.5e-3, 0.4e-3, 0.3e-3]}
//       sand:  {type: grain, file: grains.h5, id: 17}
//     grains:
//       - {shape: ball, position: [0, 0, 1.0e-3]}
//     walls:
//       - {point: [0, 0, 0], normal: [0, 0, 1], name: floor}
//     wall_friction: {floor: 0.3}        # μ of grain-wall contacts by wall name; default: material
//     wall_release_time: {gate: 0.2}     # s; the wall stops acting then (a gate)
//
// wall_friction and wall_release_time act on the walls of a scene or of an assembly (floor, back,
// side_y0, side_y1, gate): each key is a wall's name, or a prefix ending in '*' that takes every
// wall whose name starts with it (side_*: both side walls); a key that matches no wall is an
// error listing the walls. Physically the side walls of a channel experiment are glass or
// perspex, smoother than the grains: their friction is the one a user wants to vary apart.
//
// Orientation of a grain: body -> lab. For a primitive the reference frame is the primitive's
// own (semi-axes / half-extents along x, y, z as written); for a grain from grains.h5 it is the
// principal frame stored there.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "idem/dem/system.hpp"
#include "idem/levelset/grain_shape.hpp"
#include "idem/io/assembly_file.hpp"
#include "idem/io/config.hpp"
#include "idem/io/options.hpp"

namespace idem::dem {

struct ShapeSpec {
  std::string name;
  std::string type;                  // sphere | ellipsoid | box | grain
  double radius = 0;                 // m (sphere)
  std::array<double, 3> semi_axes{0, 0, 0};     // m (ellipsoid)
  std::array<double, 3> half_extents{0, 0, 0};  // m (box)
  std::string file;                  // grains.h5 (grain)
  long id = 0;                       // grain id in the file (grain)
  double voxels_per_diameter = 20;   // primitive rasterisation resolution
  double node_spacing = 0;           // m; 0: the default fraction of the diameter

  // The keys of one scene.shapes entry (those of its type), options.hpp.
  static const config::OptionTable<ShapeSpec>& options();
};

struct GrainSpec {
  std::string shape;
  std::array<double, 3> position{0, 0, 0};          // m
  std::array<double, 3> velocity{0, 0, 0};          // m/s
  std::array<double, 4> orientation{1, 0, 0, 0};    // w, x, y, z
  std::array<double, 3> angular_velocity{0, 0, 0};  // rad/s, lab
  bool fixed = false;

  // The keys of one scene.grains item, options.hpp.
  static const config::OptionTable<GrainSpec>& options();
};

struct WallSpec {
  std::string name;
  std::array<double, 3> point{0, 0, 0};     // m
  std::array<double, 3> normal{0, 0, 1};    // towards the grains
  std::array<double, 3> velocity{0, 0, 0};  // m/s

  // The keys of one scene.walls item, options.hpp.
  static const config::OptionTable<WallSpec>& options();
};

// The system of an assembly file (assemble-column): its shapes, grains, walls and material,
// with gravity `gravity` (m/s²).
System system_from_assembly(const io::Assembly& assembly, const Eigen::Vector3d& gravity);

// The six faces of the box [lo, hi] as permanent walls facing inwards, named xmin, xmax, ymin, …
// (a closed tank whose fluid box is the same: the fluid's no-slip does not stop a grain).
std::vector<Wall> box_walls(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

// The traction law's stiffnesses per area left at 0 (auto): k_n spread over the area of one node
// (a hexagonal cell, √3/2 s²) at s = spacing_fraction × the shapes' mean equivalent diameter, so
// that both laws give a node the same stiffness at that spacing; k_s per area = k_n per area /
// (2(1 + ν)). A scene takes scene.level_sets.node_spacing, an assembly run the same default (0.1).
void complete_traction(Material& material, const std::vector<Shape>& shapes, double spacing_fraction,
                       double poisson_ratio);

// The DEM shape of a level-set shape (its level set, nodes, node areas, volume, inertia), as
// scenes and assemblies make theirs.
Shape to_dem_shape(const std::string& name, const levelset::GrainShape& shape);

// A value for the walls whose name matches `pattern` (a name, or a prefix ending in '*').
struct WallSetting {
  std::string pattern;
  double value = 0;
};

struct DemScene {
  std::array<double, 3> gravity{0, 0, -9.81};  // m/s²
  Material material;
  std::string contact_law = "per_node";  // per_node | traction
  double poisson_ratio = 0.25;           // for the automatic shear stiffness
  bool shear_given = false;
  bool traction_given = false;
  double smoothing = 1.0;                // voxels, Gaussian σ for primitives' level sets
  double default_node_spacing = 0.1;     // fraction of the equivalent diameter
  std::vector<ShapeSpec> shapes;
  std::vector<GrainSpec> grains;
  std::vector<WallSpec> walls;
  std::vector<WallSetting> wall_friction;      // scene.wall_friction, in the order given
  std::vector<WallSetting> wall_release_time;  // scene.wall_release_time (s)

  // The DEM keys of `scene` and the rules between them (options.hpp).
  static const config::OptionTable<DemScene>& options();
  // Reads the DEM keys of `scene` (the fluid is read by lib/cfd). ConfigError on a bad scene:
  // an unknown shape type or shape name (with the closest), a zero normal or orientation,
  // missing required keys.
  void read(config::Section& root);
  // ConfigError "scene.KEY: ..." for what read() would refuse (a scene built in code).
  void check() const;
  bool has_grains() const { return !grains.empty(); }

  // Makes the level sets and nodes and places the grains (after check()), then applies
  // wall_friction and wall_release_time. IoError / SchemaError (exit 2) when a grains.h5 is
  // missing or wrong.
  System build() const;

  // Sets the friction and release time of the walls of `system` that wall_friction and
  // wall_release_time name (a later key over an earlier one for a wall both match). Returns one
  // line per key, "scene.wall_friction.side_*: 0.1 on side_y0, side_y1 (was 0.5, 0.5)", for the
  // log and the run file's /parameters/overrides. ConfigError naming the key when it matches no
  // wall of the system.
  std::vector<std::string> apply_wall_settings(System& system) const;
};

}  // namespace idem::dem
