// grains.vdb and grains.h5: what is written comes back, and files of the wrong kind are refused
// with an input/schema error (exit code 2, docs/command-line.md; formats in docs/file-formats.md).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "idem/core/error.hpp"
#include "idem/io/grains_file.hpp"
#include "idem/io/labels_file.hpp"
#include "idem/io/schema.hpp"
#include "idem/io/vdb.hpp"
#include "idem/levelset/grain_io.hpp"

using namespace idem;
using namespace idem::levelset;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(IDEM_BINARY_DIR) / "test-work" / "levelset_files" / name;
  fs::create_directories(p.parent_path());
  fs::remove(p);
  return p;
}
h5::FileInfo info() {
  h5::FileInfo i;
  i.creator = "test_levelset";
  return i;
}
}  // namespace

TEST(VdbFile, RoundTripKeepsTheBandAndTheSign) {
  const GrainShape s = make_sphere(1e-3, 20);
  const fs::path path = scratch("sphere.vdb");
  const double half_width = 3;
  io::write_level_sets(path.string(), {to_dense(s.phi, 17)}, half_width);
  EXPECT_EQ(io::level_set_names(path.string()), std::vector<std::string>{"grain_17"});
  const io::DenseLevelSet d = io::read_level_set(path.string(), "grain_17");
  EXPECT_EQ(d.grain_id, 17u);
  const Grid g = to_grid(d);
  ASSERT_EQ(g.dims(), s.phi.dims());
  EXPECT_NEAR((g.origin() - s.phi.origin()).norm(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(g.spacing(), s.phi.spacing());
  const double band = half_width * s.phi.spacing();
  EXPECT_NEAR(g.band(), band, 1e-6 * band);  // the background is a float
  size_t in_band = 0;
  for (size_t n = 0; n < g.values().size(); ++n) {
    const float orig = s.phi.values()[n], back = g.values()[n];
    if (std::abs(orig) < band) {
      EXPECT_EQ(back, orig) << n;  // stored as float: bit-exact
      ++in_band;
    } else {
      // Beyond the band: the background, with the right sign.
      EXPECT_FLOAT_EQ(std::abs(back), static_cast<float>(band)) << n;
      EXPECT_EQ(back < 0, orig < 0) << n;
    }
  }
  EXPECT_GT(in_band, 1000u);
  // Interpolated values and surface nodes agree.
  for (const auto& p : s.nodes.position) EXPECT_NEAR(g.value(p), s.phi.value(p), 1e-12);
}

TEST(VdbFile, MissingOrForeignFilesAreInputErrors) {
  try {
    io::read_level_sets("/no/such/file.vdb");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kInput);
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos);
  }
  const fs::path junk = scratch("junk.vdb");
  io::write_text_file(junk, "not a vdb file");
  EXPECT_THROW(io::read_level_sets(junk.string()), IoError);
  const fs::path ok = scratch("one.vdb");
  io::write_level_sets(ok.string(), {to_dense(make_sphere(1e-3, 12).phi, 3)}, 3);
  try {
    io::read_level_set(ok.string(), "grain_4");
    FAIL();
  } catch (const SchemaError& e) {
    EXPECT_NE(std::string(e.what()).find("no grid named 'grain_4'"), std::string::npos) << e.what();
  }
}

TEST(GrainsFile, RoundTripAndShapesFromFiles) {
  const GrainShape s = make_ellipsoid(Eigen::Vector3d(0.6, 0.4, 0.3) * 1e-3, 16);
  io::GrainTable t;
  t.resize(1);
  t.id[0] = 5;
  t.volume[0] = s.volume;
  t.centroid[0] = {1e-3, 2e-3, 3e-3};
  t.principal_inertia[0] = {s.principal_inertia[0], s.principal_inertia[1], s.principal_inertia[2]};
  t.orientation[0] = {s.orientation.w(), s.orientation.x(), s.orientation.y(), s.orientation.z()};
  t.equivalent_diameter[0] = s.equivalent_diameter;
  t.axes[0] = {s.axes[0], s.axes[1], s.axes[2]};
  t.sphericity_krumbein[0] = s.morphology.sphericity_krumbein;
  t.sphericity_wadell[0] = s.morphology.sphericity_wadell;
  t.roundness_wadell[0] = s.morphology.roundness_wadell;
  t.node_offset = {0};
  for (size_t n = 0; n < s.nodes.position.size(); ++n) {
    const auto& p = s.nodes.position[n];
    t.node_position.push_back({p.x(), p.y(), p.z()});
  }
  t.node_offset.push_back(t.node_position.size());
  const fs::path path = scratch("grains.h5");
  io::write_grains(path.string(), t, info());
  io::write_level_sets(io::level_set_path(path.string()), {to_dense(s.phi, 5)}, 3);
  const io::GrainTable back = io::read_grains(path.string());
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back.id[0], 5u);
  EXPECT_EQ(back.volume[0], s.volume);
  EXPECT_EQ(back.node_position.size(), s.nodes.position.size());
  EXPECT_TRUE(back.surface_area.empty() || back.surface_area.size() == 1);
  const GrainShape g = load_grain_shape(path.string(), 5);
  EXPECT_EQ(g.nodes.position.size(), s.nodes.position.size());
  EXPECT_EQ(g.phi.dims(), s.phi.dims());
  EXPECT_NEAR(g.centroid.y(), 2e-3, 0);
  EXPECT_THROW(load_grain_shape(path.string(), 6), SchemaError);
  EXPECT_EQ(load_grain_shapes(path.string()).size(), 1u);
}

TEST(GrainsFile, WrongSchemaIsAnInputError) {
  // A labels.h5 where grains.h5 is expected: SchemaError, exit 2, naming both schemas.
  const std::string labels = std::string(IDEM_SOURCE_DIR) + "/data_samples/sand_ct/truth.h5";
  try {
    io::read_grains(labels);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kInput);
    EXPECT_NE(std::string(e.what()).find("holds 'idem/labels' but 'idem/grains' is expected"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(io::read_grains("/no/such/grains.h5"), IoError);
}
