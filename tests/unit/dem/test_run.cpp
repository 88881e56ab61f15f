// The run driver: restarts continue to the same bits, bad time steps and bad states are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "analytic_shapes.hpp"
#include "idem/core/error.hpp"
#include "idem/dem/run.hpp"

using namespace idem;
namespace fs = std::filesystem;

namespace {
constexpr double kR = 0.425e-3;

// Eight spheres dropped into a box, touching and tumbling.
dem::System falling_spheres() {
  dem::System sys;
  sys.shapes.push_back(test::sphere(kR, 200));
  for (int i = 0; i < 8; ++i) {
    dem::Grain g;
    // Apart at t = 0 (centres at least 2.05 R apart, walls at least 0.1 R away).
    g.position = Eigen::Vector3d((i % 2) * 2.3 * kR + 0.05 * kR * (i % 3), ((i / 2) % 2) * 2.05 * kR, kR * (1.2 + 2.2 * (i / 4)));
    g.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d(1, 1, 0).normalized()));
    // The upper layer falls faster, so that it lands on the lower one.
    g.velocity = Eigen::Vector3d(0.01 * (i % 3), -0.02 * (i % 2), i / 4 ? -0.1 : 0.0);
    sys.grains.push_back(g);
  }
  const double L = 4.5 * kR;
  sys.walls = {{"floor", {0, 0, 0}, {0, 0, 1}},        {"x-", {-1.1 * kR, 0, 0}, {1, 0, 0}},
               {"x+", {L - kR, 0, 0}, {-1, 0, 0}},    {"y-", {0, -1.1 * kR, 0}, {0, 1, 0}},
               {"y+", {0, L - kR, 0}, {0, -1, 0}}};
  sys.assign_mass_properties();
  return sys;
}

fs::path scratch(const std::string& name) {
  fs::path d = fs::path(IDEM_BINARY_DIR) / "test-work" / "unit_dem_run";
  fs::create_directories(d);
  return d / name;
}
}  // namespace

TEST(Run, RestartFromACheckpointGivesTheSameBits) {
  dem::TimeSettings t;
  t.end_time = 0.02;
  t.output_interval = 2e-3;
  dem::DemSettings s;
  // The uninterrupted run.
  dem::System a = falling_spheres();
  dem::Runner ra(a, t, s);
  ra.run("", "cfg");
  // Half a run, a checkpoint, then a fresh runner restored from it.
  dem::System b = falling_spheres();
  dem::TimeSettings half = t;
  half.end_time = 0.01;  // a multiple of the output interval, so the frames line up
  dem::Runner rb(b, half, s);
  ASSERT_EQ(rb.time_step(), ra.time_step());
  rb.run("", "cfg");
  const fs::path ck = scratch("half.checkpoint.h5");
  rb.save_checkpoint(ck.string(), "cfg");
  dem::System c = falling_spheres();
  dem::Runner rc(c, t, s);
  rc.restore(ck.string(), "cfg");
  rc.run("", "cfg");
  for (size_t i = 0; i < a.grains.size(); ++i) {
    EXPECT_EQ(a.grains[i].position, c.grains[i].position) << "grain " << i;
    EXPECT_EQ(a.grains[i].velocity, c.grains[i].velocity) << "grain " << i;
    EXPECT_EQ(a.grains[i].body_momentum, c.grains[i].body_momentum) << "grain " << i;
    EXPECT_EQ(a.grains[i].orientation.coeffs(), c.grains[i].orientation.coeffs()) << "grain " << i;
  }
  ASSERT_EQ(ra.recording().frames.size(), rc.recording().frames.size());
  EXPECT_EQ(ra.recording().observable_values, rc.recording().observable_values);
  // The upper layer lands on the lower one at about 0.9 ms; walls cannot be reached before
  // 2 ms nor the floor before 4 ms, so contacts before 1.5 ms are between grains.
  const auto& pairs = ra.recording().observable_values[6];  // contact_pairs
  const auto& times = ra.recording().observable_time;
  double early = 0;
  for (size_t k = 0; k < times.size() && times[k] < 1.5e-3; ++k) early = std::max(early, pairs[k]);
  EXPECT_GT(early, 0.0);
  // A checkpoint from other settings is refused.
  dem::System d = falling_spheres();
  dem::Runner rd(d, t, s);
  EXPECT_THROW(rd.restore(ck.string(), "other"), SchemaError);
}

TEST(Run, ATimeStepBeyondTheStableLimitIsRefusedUnlessForced) {
  dem::System sys = falling_spheres();
  dem::TimeSettings t;
  dem::DemSettings s;
  const double critical = dem::Runner(sys, t, s).critical_step();
  t.time_step = 2.0 * critical;
  EXPECT_THROW(dem::Runner(sys, t, s), ConfigError);
  s.force_time_step = true;
  EXPECT_NO_THROW(dem::Runner(sys, t, s));
}

// Settings and a material set in code are refused in the words a bad YAML value gets.
TEST(Run, SettingsAndMaterialSetInCodeAreChecked) {
  auto message = [](auto make) -> std::string {
    try {
      make();
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "(no error)";
  };
  dem::System sys = falling_spheres();
  dem::TimeSettings t;
  dem::DemSettings s;
  s.check_interval = 0;
  EXPECT_EQ(message([&] { dem::Runner r(sys, t, s); }),
            "simulate.check_interval: value 0 is out of range; allowed: >= 1 steps");
  s = dem::DemSettings{};
  s.decomposition_axes = "xw";
  EXPECT_EQ(message([&] { dem::Runner r(sys, t, s); }),
            "simulate.decomposition_axes: expected letters among x, y, z (e.g. xyz, xz, x), got 'xw'");
  sys.material.friction = -0.1;
  EXPECT_EQ(message([&] { dem::Engine e(sys); }), "material.friction: value -0.1 is out of range; allowed: >= 0");
  sys.material.friction = 0.5;
  sys.material.law = dem::ContactLaw::kTraction;
  EXPECT_EQ(message([&] { dem::Engine e(sys); }),
            "material.normal_stiffness_per_area: the traction law needs a positive stiffness per area");
}

TEST(Run, AnUnstableTimeStepStopsWithANumericalError) {
  // Forced to 20x the critical step, the contacts blow up: the self-checks must catch it (exit 3)
  // with a message naming a grain and the step, before anything is written.
  dem::System sys = falling_spheres();
  dem::TimeSettings t;
  t.end_time = 0.05;
  dem::DemSettings s;
  s.force_time_step = true;
  t.time_step = 20.0 * dem::Runner(sys, t, s).critical_step();
  dem::Runner r(sys, t, s);
  try {
    r.run("", "");
    FAIL() << "no NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_EQ(e.code(), ExitCode::kNumerical);
    EXPECT_NE(std::string(e.what()).find("grain"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("step"), std::string::npos) << e.what();
  }
}

TEST(Run, GrainsPlacedOverlappingBeyondTheBandAreRefusedAtTheFirstStep) {
  dem::System sys = falling_spheres();
  sys.grains[1].position = sys.grains[0].position + Eigen::Vector3d(0.8 * kR, 0, 0);  // 60 % overlap
  dem::TimeSettings t;
  dem::DemSettings s;
  dem::Runner r(sys, t, s);
  try {
    r.run("", "");
    FAIL() << "no NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("placed overlapping at t = 0"), std::string::npos) << e.what();
  }
}

TEST(Run, WritesAnH5mdRun) {
  dem::System sys = falling_spheres();
  dem::TimeSettings t;
  t.end_time = 0.004;
  dem::DemSettings s;
  dem::Runner r(sys, t, s);
  const auto sum = r.run("", "");
  EXPECT_EQ(sum.frames, 5);  // t = 0, 1, 2, 3, 4 ms
  const fs::path out = scratch("run.h5");
  r.write(out.string(), {"", "", "test", "cfg", ""});
  h5::File f = h5::File::open(out.string());
  std::vector<hsize_t> shape;
  f.root().read<double>("particles/grains/position/value", &shape);
  EXPECT_EQ(shape, (std::vector<hsize_t>{5, 8, 3}));
  EXPECT_EQ(f.root().read<double>("observables/kinetic_energy_z/value").size(), static_cast<size_t>(sum.steps + 1));
}
