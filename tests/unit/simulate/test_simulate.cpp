// The simulate layer (simulate/simulate.hpp): a run reads the settings its kind uses and refuses
// the ones it would ignore; and the one coupled loop: the simulate tool's wet run and a direct
// use of coupling::CoupledRun on the same scene give the same bits.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "idem/core/error.hpp"
#include "idem/core/parallel.hpp"
#include "idem/coupling/coupled_run.hpp"
#include "idem/io/config.hpp"
#include "idem/io/h5.hpp"
#include "idem/io/schema.hpp"
#include "idem/simulate/simulate.hpp"

using namespace idem;
using simulate::RunKind;
using simulate::SimulateOptions;

namespace {

// Three spheres settling in a small closed box of water, two of them onto each other and one
// onto the floor within the run, so that contacts and the coupling both act.
const char* kWetScene = R"(scene:
  gravity: [0, 0, -9.81]
  material: {density: 2500, friction: 0.5, normal_stiffness: 2000, global_damping: 5}
  shapes:
    ball: {type: sphere, radius: 1.0e-3, voxels_per_diameter: 10}
  grains:
    - {shape: ball, position: [3.0e-3, 3.0e-3, 1.05e-3]}
    - {shape: ball, position: [3.2e-3, 3.0e-3, 3.2e-3]}
    - {shape: ball, position: [2.8e-3, 3.1e-3, 5.4e-3]}
  walls:
    - {name: floor, point: [0, 0, 0], normal: [0, 0, 1]}
  fluid:
    box: {min: [0, 0, 0], max: [6.0e-3, 6.0e-3, 8.0e-3]}
    cells: [12, 12, 16]
simulate:
  end_time: 0.03
  output_interval: 0.0125
coupling:
  fluid_output_interval: 0.0125
)";

const char* kDryScene = R"(scene:
  shapes: {ball: {type: sphere, radius: 1.0e-3, voxels_per_diameter: 10}}
  grains:
    - {shape: ball, position: [0, 0, 2.0e-3]}
  walls:
    - {name: floor, point: [0, 0, 0], normal: [0, 0, 1]}
)";

const char* kFluidScene = R"(scene:
  fluid:
    box: {min: [0, 0, 0], max: [1.0e-3, 1.0e-3, 1.0e-3]}
    cells: [8, 8, 8]
)";

SimulateOptions read_options(const std::string& yaml, const std::vector<std::string>& sets = {},
                             const std::vector<std::string>& inputs = {"scene.yaml"}) {
  config::Document doc;
  doc.merge_text(yaml, "scene.yaml");
  for (const std::string& s : sets) doc.apply_set(s);
  config::Section root = doc.root();
  SimulateOptions o;
  o.read(root, inputs);
  doc.check_unused();
  return o;
}

std::string config_error(const std::string& yaml, const std::vector<std::string>& sets,
                         const std::vector<std::string>& inputs = {"scene.yaml"}) {
  try {
    read_options(yaml, sets, inputs);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(Simulate, TheKindOfRunComesFromTheInputAndTheScene) {
  EXPECT_EQ(read_options(kDryScene).kind, RunKind::kDry);
  EXPECT_EQ(read_options(kFluidScene).kind, RunKind::kFluid);
  EXPECT_EQ(read_options(kWetScene).kind, RunKind::kWet);
  EXPECT_EQ(read_options(kWetScene, {}, {}).kind, RunKind::kAny);  // --print-config alone
  const SimulateOptions a = read_options("scene: {gravity: [0, 0, -9.81]}\n", {}, {"M01.h5"});
  EXPECT_TRUE(a.assembly);
  EXPECT_EQ(a.kind, RunKind::kDry);
  // The time keys and their defaults.
  const SimulateOptions d = read_options(kDryScene);
  EXPECT_DOUBLE_EQ(d.time.end_time, 0.45);
  EXPECT_FALSE(d.time.time_step.has_value());
  EXPECT_DOUBLE_EQ(d.time.output_interval, 1e-3);
  EXPECT_DOUBLE_EQ(d.max_output_size, 20);
}

TEST(Simulate, ASettingTheRunWouldIgnoreIsRefusedWithTheReason) {
  // A dry run has no fluid to couple to.
  std::string m = config_error(kDryScene, {"coupling.threshold=0.3"});
  EXPECT_TRUE(contains(m, "coupling.threshold (--set coupling.threshold=0.3)")) << m;
  EXPECT_TRUE(contains(m, "has no fluid")) << m;
  // A fluid alone has no grains: the DEM's keys, the grains' material and the coupling.
  m = config_error(kFluidScene, {"simulate.safety=0.5"});
  EXPECT_TRUE(contains(m, "simulate.safety")) << m;
  EXPECT_TRUE(contains(m, "a DEM setting")) << m;
  EXPECT_TRUE(contains(config_error(kFluidScene, {"scene.material.friction=0.3"}), "scene.material.friction"));
  EXPECT_TRUE(contains(config_error(kFluidScene, {"coupling.cells_per_diameter=8"}), "coupling.cells_per_diameter"));
  EXPECT_EQ(config_error(kFluidScene, {"simulate.end_time=0.1", "simulate.max_output_size=1"}), "");
  // An assembly brings its grains, shapes and walls; its material may be overridden, the contact
  // law included; a traction stiffness without the traction law would not act.
  m = config_error(kDryScene, {}, {"M01.h5"});
  EXPECT_TRUE(contains(m, "brings its own grains")) << m;
  EXPECT_EQ(read_options("scene: {}\n", {"scene.material.contact_law=traction"}, {"M01.h5"}).material_overrides,
            std::vector<std::string>{"contact_law"});
  m = config_error("scene: {}\n", {"scene.material.normal_stiffness_per_area=1e9"}, {"M01.h5"});
  EXPECT_TRUE(contains(m, "scene.material.normal_stiffness_per_area")) << m;
  EXPECT_TRUE(contains(m, "uses the per-node law")) << m;
  const SimulateOptions o =
      read_options("scene: {}\n", {"scene.material.global_damping=0", "scene.material.friction=0.3"}, {"M01.h5"});
  EXPECT_EQ(o.material_overrides, (std::vector<std::string>{"global_damping", "friction"}));
  EXPECT_DOUBLE_EQ(o.scene.material.global_damping, 0);
  // A wet run takes the coupling.
  EXPECT_DOUBLE_EQ(read_options(kWetScene, {"coupling.threshold=0.3"}).coupling.threshold, 0.3);
}

// scene.wall_friction and scene.wall_release_time set walls by name or prefix, on a scene and
// on an assembly's walls; a key that matches no wall names the walls there are, and a fluid
// alone, which has no walls, refuses them.
TEST(Simulate, WallSettingsActOnTheWallsTheyNameAndOnNoOther) {
  const SimulateOptions o = read_options("scene: {}\n",
                                         {"scene.wall_friction.side_*=0.1", "scene.wall_friction.floor=0.3",
                                          "scene.wall_release_time.gate=0.2"},
                                         {"M01.h5"});
  dem::System sys;
  sys.material.friction = 0.5;
  for (const char* name : {"floor", "back", "side_y0", "side_y1", "gate"}) {
    dem::Wall w;
    w.name = name;
    sys.walls.push_back(w);
  }
  sys.walls[4].release_time = 0;
  const std::vector<std::string> lines = o.scene.apply_wall_settings(sys);
  const std::vector<double> mu{0.3, 0.5, 0.1, 0.1, 0.5}, release{-1, -1, -1, -1, 0.2};
  for (std::size_t i = 0; i < sys.walls.size(); ++i) {
    EXPECT_DOUBLE_EQ(sys.walls[i].coulomb(sys.material), mu[i]) << sys.walls[i].name;
    EXPECT_DOUBLE_EQ(sys.walls[i].release_time, release[i]) << sys.walls[i].name;
  }
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_TRUE(contains(lines[0], "scene.wall_friction.side_*: 0.1 on side_y0, side_y1 (was 0.5, 0.5)")) << lines[0];
  EXPECT_TRUE(contains(lines[2], "scene.wall_release_time.gate: 0.2 on gate (was 0)")) << lines[2];
  // A name that matches no wall.
  const SimulateOptions bad = read_options("scene: {}\n", {"scene.wall_friction.sides=0.1"}, {"M01.h5"});
  try {
    bad.scene.apply_wall_settings(sys);
    ADD_FAILURE() << "an unmatched wall name was accepted";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(contains(e.what(), "scene.wall_friction.sides: matches no wall (walls: floor, back, side_y0")) << e.what();
  }
  // Out of range, not a map, a '*' inside the name, and a fluid alone.
  EXPECT_TRUE(contains(config_error("scene: {}\n", {"scene.wall_friction.floor=-1"}, {"M01.h5"}), "out of range"));
  EXPECT_TRUE(contains(config_error("scene: {}\n", {"scene.wall_friction=0.1"}, {"M01.h5"}), "a map of wall names"));
  EXPECT_TRUE(contains(config_error("scene: {}\n", {"scene.wall_friction.s*de=0.1"}, {"M01.h5"}), "prefix ending"));
  EXPECT_TRUE(contains(config_error(kFluidScene, {"scene.wall_friction.floor=0.1"}), "scene.wall_friction"));
  // A scene's walls take them when the scene is built.
  const SimulateOptions scene = read_options(kDryScene, {"scene.wall_friction.floor=0.2"});
  const dem::System built = scene.scene.build();
  EXPECT_DOUBLE_EQ(built.walls.at(0).coulomb(built.material), 0.2);
}

TEST(Simulate, WetOutputSizeCountsBothSeriesOfFrames) {
  // 100 grains over 11 frames at 13 doubles, 1000 cells over 3 frames at 5 doubles; an end time
  // off the frame grid adds the final frame.
  EXPECT_DOUBLE_EQ(coupling::run_output_bytes(100, 1000, 1.0, 0.1, 0.5), 11.0 * 100 * 13 * 8 + 3.0 * 1000 * 5 * 8);
  EXPECT_DOUBLE_EQ(coupling::run_output_bytes(100, 1000, 1.05, 0.1, 0.5), 12.0 * 100 * 13 * 8 + 4.0 * 1000 * 5 * 8);
}

// The tool's loop is the coupled run's: simulate on a wet scene, and CoupledRun stepped here on
// the same scene, end in the same state to the last bit (grains and fluid). Both on one thread.
// The end time is off the frame grid, so that the last frames hold the end state.
TEST(CoupledRun, TheToolsWetRunIsTheCoupledRunsBitForBit) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(IDEM_BINARY_DIR) / "test-work" / "simulate_same_loop";
  fs::create_directories(dir);
  const fs::path scene = dir / "wet.yaml", run_file = dir / "wet.h5";
  std::ofstream(scene) << kWetScene;
  const std::string cmd = std::string(IDEM_BINARY_DIR) + "/bin/simulate -q --threads 1 " + scene.string() + " -o " +
                          run_file.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;

  set_thread_count(1);
  const SimulateOptions o = read_options(kWetScene);
  dem::System system = o.scene.build();
  coupling::WetRunSettings s;
  s.time = o.time;
  s.dem = o.dem;
  s.fluid = o.fluid;
  s.coupling = o.coupling;
  coupling::CoupledRun run(system, s);
  while (!run.done()) run.step();
  ASSERT_GT(run.fluid_steps(), 1);

  const h5::File f = h5::File::open(run_file.string(), schema::kRun.name, schema::kRun.major);
  std::vector<hsize_t> shape;
  const std::vector<double> x = f.root().read<double>("particles/grains/position/value", &shape, 3);
  const std::vector<double> v = f.root().read<double>("particles/grains/velocity/value", nullptr, 3);
  const std::size_t n = system.grains.size();
  ASSERT_EQ(shape[1], n);
  const std::size_t last = (shape[0] - 1) * n * 3;
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(x[last + 3 * i + a], system.grains[i].position[a]) << "grain " << i << " axis " << a;
      EXPECT_EQ(v[last + 3 * i + a], system.grains[i].velocity[a]) << "grain " << i << " axis " << a;
    }
  EXPECT_GT(system.grains[0].position.z() - 1.0e-3, -0.2e-3);  // the bottom sphere rests near the floor
  std::vector<hsize_t> fshape;
  const std::vector<double> u = f.root().read<double>("fields/fluid/velocity/value", &fshape);
  std::vector<double> mine;
  run.coupling().fluid().cell_velocities(mine);
  const std::size_t per_frame = mine.size();
  ASSERT_EQ(u.size() % per_frame, 0u);
  const std::size_t off = u.size() - per_frame;
  std::size_t differ = 0;
  for (std::size_t c = 0; c < per_frame; ++c) differ += u[off + c] != mine[c];
  EXPECT_EQ(differ, 0u) << "of " << per_frame << " fluid velocity components in the last frame";
}
