// The run file of a fluid run (docs/file-formats.md): H5MD groups, the field snapshots with their
// origin and spacing, frames only at output_interval, atomic creation, and the XDMF beside it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "idem/cfd/output.hpp"
#include "idem/cfd/run.hpp"
#include "idem/io/h5.hpp"

using namespace idem;
using namespace idem::cfd;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  fs::path d = fs::path(IDEM_BINARY_DIR) / "test-work" / "unit_cfd_output";
  fs::create_directories(d);
  fs::remove_all(d / name);
  return d / name;
}

FluidOptions small_box() {
  FluidOptions o;
  o.density = 1000;
  o.kinematic_viscosity = 1e-3;
  o.grid.cells = {6, 4, 5};
  o.grid.lo = {0.1, 0.2, 0.3};
  o.grid.hi = {0.7, 0.6, 0.8};
  o.boundaries[face_index(0, 0)].velocity = {0.05, 0, 0};
  o.boundaries[face_index(0, 1)].type = BoundaryType::kOutlet;
  o.boundaries[face_index(1, 0)].type = o.boundaries[face_index(1, 1)].type = BoundaryType::kPeriodic;
  o.gravity = {0, 0, -9.81};
  return o;
}
}  // namespace

TEST(FluidOutput, RunFileHoldsTheFields) {
  // Its own folder: the check for leftover temporaries below must not see another test's writes.
  const fs::path dir = scratch("run");
  fs::create_directories(dir);
  const fs::path p = dir / "run.h5";
  RunTime sim;
  sim.end_time = 0.5;
  sim.output_interval = 0.2;  // frames at 0, 0.2, 0.4: not at the end time
  const auto summary = run_fluid(small_box(), sim, p.string(), {kRunSchema, kRunSchemaVersion, "test", "a: 1\n", ""});
  EXPECT_EQ(summary.frames, 3);
  EXPECT_NEAR(summary.end_time, 0.5, 1e-12);
  ASSERT_TRUE(fs::exists(p));
  ASSERT_TRUE(fs::exists(FluidRunWriter::xdmf_path(p.string())));
  for (auto& e : fs::directory_iterator(p.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".part-"), std::string::npos) << "temporary left: " << e.path();

  h5::File f = h5::File::open(p.string(), kRunSchema, 1);
  const auto& r = f.root();
  EXPECT_TRUE(r.has("h5md"));
  std::vector<hsize_t> shape;
  r.read<double>("fields/fluid/velocity/value", &shape);
  EXPECT_EQ(shape, (std::vector<hsize_t>{3, 5, 4, 6, 3}));
  r.read<double>("fields/fluid/pressure/value", &shape);
  EXPECT_EQ(shape, (std::vector<hsize_t>{3, 5, 4, 6}));
  const auto vf = r.read<double>("fields/fluid/void_fraction/value", &shape);
  EXPECT_EQ(shape, (std::vector<hsize_t>{3, 5, 4, 6}));
  for (double v : vf) EXPECT_EQ(v, 1.0);
  const auto t = r.read<double>("fields/fluid/velocity/time");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_NEAR(t[1], 0.2, 1e-12);
  EXPECT_NEAR(t[2], 0.4, 1e-12);
  const auto origin = r.attr_doubles("origin", "fields/fluid/velocity");
  const auto spacing = r.attr_doubles("spacing", "fields/fluid/pressure/value");
  EXPECT_NEAR(origin[0], 0.15, 1e-15);
  EXPECT_NEAR(origin[2], 0.35, 1e-15);
  EXPECT_NEAR(spacing[1], 0.1, 1e-15);
  EXPECT_EQ(r.attr_string("unit", "fields/fluid/velocity/value"), "m/s");
  EXPECT_EQ(r.attr_string("unit", "fields/fluid/pressure/value"), "Pa");
  // The grain groups of the run contract, with no grains.
  r.read<double>("particles/grains/position/value", &shape);
  EXPECT_EQ(shape, (std::vector<hsize_t>{3, 0, 3}));
  EXPECT_EQ(r.read<double>("observables/kinetic_energy_x/value").size(), 3u);
  EXPECT_GT(r.read<double>("observables/fluid/kinetic_energy/value")[2], 0.0);
  // Hydrostatic pressure: at rest (frame 0) the top cells are shallower than the bottom ones.
  const auto pr = r.read<double>("fields/fluid/pressure/value");
  EXPECT_NEAR(pr[0] - pr[4 * 4 * 6], 1000 * 9.81 * 0.4, 1e-6);  // bottom minus top row, Δz = 0.4 m

  std::ifstream x(FluidRunWriter::xdmf_path(p.string()));
  std::stringstream ss;
  ss << x.rdbuf();
  const std::string text = ss.str();
  EXPECT_NE(text.find("CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_NE(text.find("TopologyType=\"3DCoRectMesh\" Dimensions=\"5 4 6\""), std::string::npos);
  EXPECT_NE(text.find("ORIGIN_DXDYDZ"), std::string::npos);
  EXPECT_NE(text.find("run.h5:/fields/fluid/velocity/value"), std::string::npos);
  EXPECT_NE(text.find("<Time Value=\"0.40000000000000002\"/>"), std::string::npos);
}

TEST(FluidOutput, XdmfPath) {
  EXPECT_EQ(FluidRunWriter::xdmf_path("out/run.h5"), "out/run.xdmf");
  EXPECT_EQ(FluidRunWriter::xdmf_path("run"), "run.xdmf");
}
