// The file contracts (idem/io/contracts.hpp) on files made in-process by idem's own writers:
// labels.h5, edt-build's grains.h5 + grains.vdb, an assembly with its .vdb, a DEM run and its
// checkpoint. Each passes as written; copies broken one way at a time are refused, with the object
// at fault named. (The checker is in lib/io; this test links idem::dem to make the run.)
#include <gtest/gtest.h>

#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "idem/core/error.hpp"
#include "idem/dem/run.hpp"
#include "idem/dem/scene.hpp"
#include "idem/io/assembly_file.hpp"
#include "idem/io/contracts.hpp"
#include "idem/io/grains_file.hpp"
#include "idem/io/h5.hpp"
#include "idem/io/labels_file.hpp"
#include "idem/io/vdb.hpp"
#include "idem/levelset/edt_build.hpp"

using namespace idem;
namespace fs = std::filesystem;

namespace {

constexpr double kVoxel = 40e-6;

// A folder per test: ctest runs each test in its own process, several at once.
const fs::path& dir() {
  static const fs::path d = [] {
    fs::path p = fs::path(IDEM_BINARY_DIR) / "test-work" / "unit_contracts" /
                 ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(p);
    fs::create_directories(p / "good");
    return p;
  }();
  return d;
}

h5::FileInfo info(const std::string& schema = "", const std::string& version = "") {
  return {schema, version, "test_contracts", "test: {}\n", "in.h5"};
}

// The good files, made once: two spheres of voxels (radius 8 and 6 voxels) -> labels.h5 ->
// grains.h5 + grains.vdb -> an assembly of three grains on a floor -> a 4 ms dry run and a
// checkpoint at its end.
struct Good {
  fs::path labels, grains, assembly, run, checkpoint;
};

const Good& good() {
  static const Good g = [] {
    Good f;
    const fs::path d = dir() / "good";
    f.labels = d / "labels.h5";
    f.grains = d / "grains.h5";
    f.assembly = d / "M01.h5";
    f.run = d / "run.h5";
    f.checkpoint = d / "run.checkpoint.h5";

    io::LabelVolume v;
    v.labels = Array3<std::uint32_t>(24, 24, 40, 0);
    for (size_t z = 0; z < 24; ++z)
      for (size_t y = 0; y < 24; ++y)
        for (size_t x = 0; x < 40; ++x) {
          const double a = (x - 11.3) * (x - 11.3) + (y - 11.8) * (y - 11.8) + (z - 12.1) * (z - 12.1);
          const double b = (x - 29.6) * (x - 29.6) + (y - 12.2) * (y - 12.2) + (z - 11.7) * (z - 11.7);
          if (a < 64) v.labels(z, y, x) = 3;
          if (b < 36) v.labels(z, y, x) = 7;
        }
    v.voxel_size = kVoxel;
    v.voxel_size_zyx = {kVoxel, kVoxel, kVoxel};
    io::count_labels(v);
    io::write_labels(f.labels.string(), v, info());

    levelset::edt_build(levelset::EdtBuildOptions{}, f.labels.string(), f.grains.string(), info());

    io::Assembly a;
    a.shapes = io::read_grains(f.grains.string());
    a.shapes.skipped_id.clear();
    a.shapes.skipped_voxel_count.clear();
    a.shapes.skipped_reason.clear();
    for (size_t s = 0; s < a.shapes.size(); ++s) {
      io::DenseLevelSet ls = io::read_level_set(io::level_set_path(f.grains.string()), io::level_set_name(a.shapes.id[s]));
      ls.name = io::level_set_name(static_cast<std::uint32_t>(s + 1));
      a.level_sets.push_back(std::move(ls));
    }
    for (int i = 0; i < 3; ++i) {
      a.grain_shape.push_back(i % 2);
      a.position.push_back({1.0e-3 * i, 0, 0.5e-3});
      a.orientation.push_back({1, 0, 0, 0});
      a.velocity.push_back({0, 0, 0});
      a.angular_velocity.push_back({0, 0, 0});
    }
    a.walls.push_back({"floor", {0, 0, 0}, {0, 0, 1}, {0, 0, 0}, -1});
    a.mean_sphericity = 0.99;
    a.mean_sphericity_wadell = 0.98;
    a.mean_roundness = 0.9;
    a.source = f.grains.string();
    io::write_assembly(f.assembly.string(), a, info());

    dem::System sys = dem::system_from_assembly(io::read_assembly(f.assembly.string()), Eigen::Vector3d(0, 0, -9.81));
    dem::TimeSettings t;
    t.end_time = 4e-3;
    t.output_interval = 1e-3;
    dem::Runner runner(sys, t, dem::DemSettings{});
    runner.run("", "cfg");
    dem::RunMetadata meta;
    meta.morphology = 1;
    meta.source = f.assembly.string();
    runner.write(f.run.string(), info("idem/run", "1.0"), meta);
    runner.save_checkpoint(f.checkpoint.string(), "cfg");
    return f;
  }();
  return g;
}

std::string problems_of(const io::ContractReport& r) {
  std::string s;
  for (const auto& p : r.problems) s += "\n  " + p;
  return s;
}

// True when some problem line starts with `object` and contains `text`.
bool names(const io::ContractReport& r, const std::string& object, const std::string& text) {
  for (const auto& p : r.problems)
    if (p.rfind(object, 0) == 0 && p.find(text) != std::string::npos) return true;
  return false;
}

// A copy of a good file (and of the .vdb beside it, when there is one) in a folder of its own, so
// that the copy keeps its file name, edited by `edit` on the file opened for writing.
fs::path broken(const std::string& name, const fs::path& source, const std::function<void(h5::Group&)>& edit) {
  const fs::path d = dir() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  const fs::path p = d / source.filename();
  fs::copy_file(source, p);
  const fs::path vdb = io::level_set_path(source.string());
  if (fs::exists(vdb)) fs::copy_file(vdb, io::level_set_path(p.string()));
  {
    h5::Group root(h5::Id(H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose), p.string(), "/");
    edit(root);
  }
  return p;
}

void remove(h5::Group& root, const std::string& object) { ASSERT_GE(H5Ldelete(root.id(), object.c_str(), H5P_DEFAULT), 0) << object; }

void remove_attr(h5::Group& root, const std::string& object, const std::string& name) {
  ASSERT_GE(H5Adelete_by_name(root.id(), object.c_str(), name.c_str(), H5P_DEFAULT), 0) << object << " " << name;
}

}  // namespace

TEST(Contracts, FilesAsIdemWritesThemPass) {
  const Good& g = good();
  for (const fs::path& p : {g.labels, g.grains, g.assembly, g.run, g.checkpoint}) {
    const io::ContractReport r = io::check_file(p.string());
    EXPECT_TRUE(r.ok()) << p << problems_of(r);
    EXPECT_TRUE(r.opened);
  }
  EXPECT_EQ(io::check_file(g.grains.string()).schema, "idem/grains");
  EXPECT_EQ(io::check_file(g.run.string()).schema_version, "1.0");
}

// An assembly's walls come back with their names (scene.wall_friction and wall_release_time
// address them by name), and the run file lists the names and the friction that acted.
TEST(Contracts, WallNamesSurviveTheAssemblyAndReachTheRun) {
  const io::Assembly a = io::read_assembly(good().assembly.string());
  ASSERT_EQ(a.walls.size(), 1u);
  EXPECT_EQ(a.walls[0].name, "floor");
  const h5::File run = h5::File::open(good().run.string());
  EXPECT_EQ(run.root().group("parameters").read_strings("wall_name"), std::vector<std::string>{"floor"});
  EXPECT_EQ(run.root().group("parameters").read<double>("wall_friction"), std::vector<double>{0.5});
}

TEST(Contracts, ALabelsFileWithoutUnitOrWithWrongCountsIsNamed) {
  const auto r1 = io::check_file(broken("labels_unit", good().labels, [](h5::Group& root) { remove_attr(root, "labels", "unit"); }).string());
  EXPECT_TRUE(names(r1, "/labels", "has no 'unit' attribute (expected '1')")) << problems_of(r1);
  const auto r2 = io::check_file(broken("labels_counts", good().labels, [](h5::Group& root) {
                                   remove(root, "grains/voxel_count");
                                   root.write("grains/voxel_count", std::vector<std::uint64_t>{5, 5});
                                 }).string());
  EXPECT_TRUE(names(r2, "/grains/voxel_count", "voxels here")) << problems_of(r2);
  const auto r3 = io::check_file(broken("labels_size", good().labels, [](h5::Group& root) {
                                   remove_attr(root, "labels", "voxel_size");
                                   remove_attr(root, "/", "voxel_size");
                                 }).string());
  EXPECT_TRUE(names(r3, "/labels", "no 'voxel_size' attribute")) << problems_of(r3);
}

TEST(Contracts, AGrainsFileMissingAColumnOrWithAWrongWidthOrUnitIsNamed) {
  const auto r1 = io::check_file(broken("grains_volume", good().grains, [](h5::Group& root) { remove(root, "grains/volume"); }).string());
  EXPECT_FALSE(r1.ok());
  EXPECT_TRUE(names(r1, "/grains/volume", "missing dataset")) << problems_of(r1);
  const auto r2 = io::check_file(broken("grains_width", good().grains, [](h5::Group& root) {
                                   remove(root, "grains/centroid");
                                   root.write("grains/centroid", std::vector<std::array<double, 2>>{{0, 0}, {1, 1}}, {"m"});
                                 }).string());
  EXPECT_TRUE(names(r2, "/grains/centroid", "has shape [2][2], expected [2][3]")) << problems_of(r2);
  const auto r3 = io::check_file(broken("grains_unit", good().grains, [](h5::Group& root) {
                                   root.set_attr("unit", "mm", "grains/axes");
                                 }).string());
  EXPECT_TRUE(names(r3, "/grains/axes", "unit is 'mm', expected 'm'")) << problems_of(r3);
  EXPECT_EQ(r3.problems.size(), 1u) << problems_of(r3);
  const auto r4 = io::check_file(broken("grains_root", good().grains, [](h5::Group& root) { remove_attr(root, "/", "creator"); }).string());
  EXPECT_TRUE(names(r4, "attribute 'creator'", "missing")) << problems_of(r4);
  const auto r5 = io::check_file(broken("grains_quaternion", good().grains, [](h5::Group& root) {
                                   remove(root, "grains/orientation");
                                   root.write("grains/orientation", std::vector<std::array<double, 4>>{{1, 0, 0, 0}, {2, 0, 0, 0}}, {"1"});
                                 }).string());
  EXPECT_TRUE(names(r5, "/grains/orientation", "row 1 has length 2")) << problems_of(r5);
  const auto r6 = io::check_file(broken("grains_inertia", good().grains, [](h5::Group& root) {
                                   remove(root, "grains/principal_inertia");
                                   root.write("grains/principal_inertia", std::vector<std::array<double, 3>>{{1, 1, 1}, {1, 1, 3}},
                                              {"m^5"});
                                 }).string());
  EXPECT_TRUE(names(r6, "/grains/principal_inertia", "row 1 is (1, 1, 3), not the principal moments of a body"))
      << problems_of(r6);
}

TEST(Contracts, AGrainsFileWithoutItsLevelSetsIsNamed) {
  const fs::path p = broken("grains_vdb", good().grains, [](h5::Group&) {});
  fs::remove(io::level_set_path(p.string()));
  const auto r = io::check_file(p.string());
  EXPECT_TRUE(names(r, "grains.vdb", "missing")) << problems_of(r);
  // Level sets of other grains: the file's grids are not named after its ids.
  const fs::path q = broken("grains_other_vdb", good().grains, [](h5::Group& root) {
    remove(root, "grains/id");
    root.write("grains/id", std::vector<std::uint32_t>{30, 70});
  });
  const auto s = io::check_file(q.string());
  EXPECT_TRUE(names(s, "grains.vdb", "has no grid for 2 of the 2 rows (first: 'grain_30')")) << problems_of(s);
  EXPECT_TRUE(names(s, "grains.vdb", "grid 'grain_3' belongs to no row")) << problems_of(s);
}

TEST(Contracts, AnAssemblyWhoseGrainsReferToMissingShapesIsNamed) {
  const auto r = io::check_file(broken("assembly_shape", good().assembly, [](h5::Group& root) {
                                  remove(root, "grains/shape");
                                  root.write("grains/shape", std::vector<std::int64_t>{0, 1, 5});
                                }).string());
  EXPECT_TRUE(names(r, "/grains/shape", "refers to shape 5, /shapes has 2 rows")) << problems_of(r);
  const auto m = io::check_file(broken("assembly_material", good().assembly, [](h5::Group& root) {
                                  remove(root, "material/friction");
                                }).string());
  EXPECT_TRUE(names(m, "/material/friction", "missing dataset")) << problems_of(m);
}

TEST(Contracts, ARunMissingAnObservableOrWithABadConditionIsNamed) {
  const auto r1 = io::check_file(broken("run_energy", good().run, [](h5::Group& root) { remove(root, "observables/kinetic_energy_z"); }).string());
  EXPECT_TRUE(names(r1, "/observables/kinetic_energy_z", "missing group")) << problems_of(r1);
  const auto r2 = io::check_file(broken("run_condition", good().run, [](h5::Group& root) {
                                   root.set_attr("condition", "muddy", "parameters");
                                 }).string());
  EXPECT_TRUE(names(r2, "/parameters attribute 'condition'", "is 'muddy', expected dry or wet")) << problems_of(r2);
  const auto r3 = io::check_file(broken("run_frames", good().run, [](h5::Group& root) {
                                   remove(root, "particles/grains/velocity/time");
                                   root.write("particles/grains/velocity/time", std::vector<double>{0, 1}, {"s"});
                                 }).string());
  EXPECT_TRUE(names(r3, "/particles/grains/velocity/time", "has shape [2], expected [")) << problems_of(r3);
  const auto r4 = io::check_file(broken("run_mass", good().run, [](h5::Group& root) { remove_attr(root, "parameters/grain_mass", "unit"); }).string());
  EXPECT_TRUE(names(r4, "/parameters/grain_mass", "has no 'unit' attribute (expected 'kg')")) << problems_of(r4);
  const auto r5 = io::check_file(broken("run_fluid", good().run, [](h5::Group& root) { root.require_group("fields/fluid"); }).string());
  EXPECT_TRUE(names(r5, "/fields/fluid", "present in a dry run")) << problems_of(r5);
}

TEST(Contracts, ACheckpointWithoutVelocitiesIsNamed) {
  const auto r = io::check_file(broken("checkpoint", good().checkpoint, [](h5::Group& root) { remove(root, "state/velocity"); }).string());
  EXPECT_TRUE(names(r, "/state/velocity", "missing dataset")) << problems_of(r);
}

TEST(Contracts, FilesThatAreNotIdemFilesAreNamed) {
  const fs::path text = dir() / "not_hdf5.h5";
  std::ofstream(text) << "not an HDF5 file\n";
  const auto r1 = io::check_file(text.string());
  EXPECT_FALSE(r1.opened);
  ASSERT_EQ(r1.problems.size(), 1u);
  EXPECT_EQ(r1.problems[0], "cannot open: not an HDF5 file");
  const auto r2 = io::check_file((dir() / "absent.h5").string());
  EXPECT_FALSE(r2.ok());
  EXPECT_EQ(r2.problems.at(0), "cannot open: no such file");
  const auto r3 = io::check_file(broken("schema", good().labels, [](h5::Group& root) { root.set_attr("schema", "idem/lables"); }).string());
  EXPECT_TRUE(names(r3, "attribute 'schema'", "is 'idem/lables', which has no contract here")) << problems_of(r3);
  const auto r4 = io::check_file(broken("version", good().labels, [](h5::Group& root) { root.set_attr("schema_version", "2.0"); }).string());
  EXPECT_TRUE(names(r4, "attribute 'schema_version'", "this build reads version 1.x")) << problems_of(r4);
}
