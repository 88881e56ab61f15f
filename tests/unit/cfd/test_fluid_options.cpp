// scene.fluid as docs/command-line.md and the README write it, and the inconsistent settings that must be refused
// with a ConfigError that gives the reason (exit 1).
#include <gtest/gtest.h>

#include "idem/cfd/run.hpp"
#include "idem/core/error.hpp"
#include "idem/io/config.hpp"

using namespace idem;
using namespace idem::cfd;

namespace {

// What simulate reads for the fluid: scene.gravity and scene.fluid (the time keys are the
// simulate layer's, tested there).
struct SceneOptions {
  FluidOptions fluid;
  bool wet = false;
};

// Reads `yaml` as simulate reads a scene's fluid (the grains' keys are the DEM's, skipped
// here); returns the options, or throws what reading throws.
SceneOptions read_scene(const std::string& yaml) {
  config::Document doc;
  doc.merge_text(yaml, "scene.yaml");
  auto root = doc.root();
  SceneOptions o;
  root.skip("simulate");
  auto scene = root.section("scene");
  scene.read("gravity", o.fluid.gravity);
  for (const char* key : {"material", "shapes", "grains", "walls"}) scene.skip(key);
  o.wet = o.fluid.read(scene);
  if (o.wet) o.fluid.check();
  doc.check_unused();
  return o;
}

std::string config_error(const std::string& yaml) {
  try {
    read_scene(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kDesignScene = R"(scene:
  gravity: [0, 0, -9.81]
  fluid:
    density: 1000
    kinematic_viscosity: 1.0e-6
    box: {min: [0, 0, 0], max: [0.01, 0.001, 0.01]}
    cells: [100, 10, 100]
    boundaries: {x-: wall, x+: wall, y-: periodic, y+: periodic,
                 z-: wall, z+: {type: wall, velocity: [1, 0, 0]}}
simulate:
  end_time: 0.45
  time_step: auto
  output_interval: 1.0e-3
)";

std::string with_boundaries(const std::string& b) {
  return "scene:\n  fluid:\n    box: {min: [0, 0, 0], max: [1, 1, 1]}\n    cells: [8, 8, 8]\n    boundaries: " + b + "\n";
}

}  // namespace

TEST(FluidOptions, ReadsTheDesignScene) {
  const SceneOptions o = read_scene(kDesignScene);
  ASSERT_TRUE(o.wet);
  EXPECT_DOUBLE_EQ(o.fluid.density, 1000);
  EXPECT_DOUBLE_EQ(o.fluid.kinematic_viscosity, 1e-6);
  EXPECT_EQ(o.fluid.grid.cells, (std::array<int, 3>{100, 10, 100}));
  EXPECT_DOUBLE_EQ(o.fluid.grid.hi[1], 0.001);
  EXPECT_EQ(o.fluid.boundaries[face_index(1, 0)].type, BoundaryType::kPeriodic);
  EXPECT_EQ(o.fluid.boundaries[face_index(2, 1)].type, BoundaryType::kWall);
  EXPECT_DOUBLE_EQ(o.fluid.boundaries[face_index(2, 1)].velocity[0], 1.0);
  EXPECT_DOUBLE_EQ(o.fluid.gravity[2], -9.81);
}

TEST(FluidOptions, ADrySceneHasNoFluid) {
  EXPECT_FALSE(read_scene("scene:\n  gravity: [0, 0, -9.81]\n").wet);
}

TEST(FluidOptions, PeriodicNeedsBothFaces) {
  const std::string e = config_error(with_boundaries("{x-: periodic, x+: wall}"));
  EXPECT_NE(e.find("scene.fluid.boundaries"), std::string::npos) << e;
  EXPECT_NE(e.find("x- is periodic but x+ is wall"), std::string::npos) << e;
  EXPECT_NE(e.find("scene.yaml"), std::string::npos) << e;  // where the setting came from
}

TEST(FluidOptions, ClosedBoxWithNetInflow) {
  const std::string e = config_error(with_boundaries("{x-: {type: wall, velocity: [0.5, 0, 0]}}"));
  EXPECT_NE(e.find("closed (no outlet)"), std::string::npos) << e;
  EXPECT_NE(e.find("x- 0.5"), std::string::npos) << e;
  // Balanced walls, or an outlet, are fine.
  EXPECT_NO_THROW(read_scene(with_boundaries(
      "{x-: {type: wall, velocity: [0.5, 0, 0]}, x+: {type: wall, velocity: [0.5, 0, 0]}}")));
  EXPECT_NO_THROW(read_scene(with_boundaries("{x-: {type: wall, velocity: [0.5, 0, 0]}, x+: outlet}")));
}

TEST(FluidOptions, UnknownBoundaryTypeSuggests) {
  const std::string e = config_error(with_boundaries("{x-: wal}"));
  EXPECT_NE(e.find("'wal' is not one of: wall, slip, periodic, outlet; did you mean 'wall'?"), std::string::npos) << e;
  const std::string e2 = config_error(with_boundaries("{x-: {type: outlett}}"));
  EXPECT_NE(e2.find("did you mean 'outlet'?"), std::string::npos) << e2;
}

TEST(FluidOptions, UnknownFaceOrKeySuggests) {
  const std::string e = config_error(with_boundaries("{x_: wall}"));
  EXPECT_NE(e.find("unknown key 'scene.fluid.boundaries.x_'"), std::string::npos) << e;
  const std::string e2 = config_error("scene:\n  fluid:\n    box: {min: [0, 0, 0], max: [1, 1, 1]}\n    cells: [4, 4, 4]\n    densty: 3\n");
  EXPECT_NE(e2.find("did you mean 'density'?"), std::string::npos) << e2;
}

TEST(FluidOptions, VelocityOnlyOnWalls) {
  const std::string e = config_error(with_boundaries("{x-: {type: slip, velocity: [0, 1, 0]}}"));
  EXPECT_NE(e.find("x- is slip: only a wall takes a velocity"), std::string::npos) << e;
}

TEST(FluidOptions, RequiredAndRanges) {
  EXPECT_NE(config_error("scene:\n  fluid:\n    cells: [4, 4, 4]\n").find("'scene.fluid.box' is missing"), std::string::npos);
  EXPECT_NE(config_error("scene:\n  fluid:\n    box: {min: [0, 0, 0], max: [1, 1, 1]}\n").find("'scene.fluid.cells' is missing"),
            std::string::npos);
  EXPECT_NE(config_error("scene:\n  fluid:\n    box: {min: [0, 0, 0], max: [1, 1, 1]}\n    cells: [4, 4, 4]\n    density: -1\n")
                .find("out of range"),
            std::string::npos);
  EXPECT_NE(config_error("scene:\n  fluid:\n    box: {min: [0, 0, 0], max: [1, 0, 1]}\n    cells: [4, 4, 4]\n")
                .find("box.max must exceed box.min along y"),
            std::string::npos);
  // A no-slip wall needs two cells along its normal (the quadratic wall closure).
  EXPECT_NE(config_error("scene:\n  fluid:\n    box: {min: [0, 0, 0], max: [1, 1, 1]}\n    cells: [4, 1, 4]\n")
                .find("needs at least 2 cells along y"),
            std::string::npos);
}

TEST(FluidOptions, CheckInCode) {
  FluidOptions o;
  o.grid.cells = {4, 4, 4};
  o.boundaries[face_index(2, 0)].type = BoundaryType::kPeriodic;
  EXPECT_THROW(o.check(), ConfigError);
  o.boundaries[face_index(2, 1)].type = BoundaryType::kPeriodic;
  EXPECT_NO_THROW(o.check());
}
