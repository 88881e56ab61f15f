// The whole analysis in process, on run files written here with known answers: the tables hold
// the exact displacements, runouts and fits, the figures and the ParaView series are written,
// and files that are not runs are refused before anything is written.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "idem/analysis/analyze.hpp"
#include "idem/analysis/measures.hpp"
#include "idem/analysis/paraview.hpp"
#include "idem/analysis/run_data.hpp"
#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"
#include "synthetic_run.hpp"

using namespace idem;
using namespace idem::analysis;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  fs::path d = fs::path(IDEM_BINARY_DIR) / "test-work" / "unit_analysis" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A table: header -> column, rows of text.
struct Csv {
  std::map<std::string, size_t> col;
  std::vector<std::vector<std::string>> rows;
  const std::string& at(size_t r, const std::string& c) const { return rows.at(r).at(col.at(c)); }
  double num(size_t r, const std::string& c) const { return std::stod(at(r, c)); }
};
Csv read_csv(const fs::path& p) {
  std::ifstream in(p);
  Csv t;
  std::string line;
  std::getline(in, line);
  auto head = split(line, ',');
  for (size_t i = 0; i < head.size(); ++i) t.col[head[i]] = i;
  while (std::getline(in, line))
    if (!line.empty()) t.rows.push_back(split(line, ','));
  return t;
}

bool is_png(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in && std::string(sig + 1, 3) == "PNG" && fs::file_size(p) > 10000;
}

size_t temporaries_in(const fs::path& dir) {
  size_t n = 0;
  for (auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".part-") != std::string::npos) ++n;
  return n;
}

constexpr double kAlpha = 7.0649, kBeta = 0.0117;

// A run of a 3-wide, 4-high column of touching grains of diameter d that slides as a block by
// x_disp·d along x and drops by z_drop·d (the bottom layer into the floor, which does not matter
// here): every grain moves the same, so x_disp, z_disp and runout are exactly x_disp, z_drop and
// x_disp. Energies: E_x = c·m g d·sin²(π t / T) per grain, sampled at 201 steps.
test::SyntheticRun block_run(double sphericity, double x_disp, double z_drop, double d, const std::string& condition,
                             int morphology) {
  test::SyntheticRun r;
  r.condition = condition;
  r.morphology = morphology;
  r.sphericity = sphericity;
  const size_t n = 12;
  const double m = 2500 * M_PI * d * d * d / 6;
  r.mass.assign(n, m);
  r.diameter.assign(n, d);
  std::vector<std::array<double, 3>> x0, x1, v;
  for (size_t i = 0; i < n; ++i) {
    x0.push_back({(0.5 + i % 3) * d, 0.5 * d, (0.5 + i / 3) * d});
    x1.push_back({x0.back()[0] + x_disp * d, x0.back()[1], x0.back()[2] - z_drop * d});
  }
  const double T = 0.1;
  for (int f = 0; f <= 10; ++f) {
    const double t = T * f / 10, s = f / 10.0;
    std::vector<std::array<double, 3>> x;
    for (size_t i = 0; i < n; ++i)
      x.push_back({x0[i][0] + s * (x1[i][0] - x0[i][0]), x0[i][1], x0[i][2] + s * (x1[i][2] - x0[i][2])});
    std::vector<std::array<double, 3>> vel(n, {x_disp * d / T, 0, -z_drop * d / T});
    if (f == 10) vel.assign(n, {0, 0, 0});
    r.add_frame(t, x, vel);
  }
  const double mgd = m * 9.81 * d;
  for (int k = 0; k <= 200; ++k) {
    const double t = T * k / 200;
    r.energy_time.push_back(t);
    r.energy_x.push_back(0.1 * x_disp * mgd * std::pow(std::sin(M_PI * t / T), 2));
    r.energy_z.push_back(0.5 * mgd * std::pow(std::sin(M_PI * t / T), 2));
  }
  return r;
}

}  // namespace

TEST(RunFile, ReadsWhatSimulateWrites) {
  const fs::path dir = scratch("read");
  test::SyntheticRun s = block_run(0.85, 1.5, 0.25, 0.8e-3, "wet", 7);
  test::write_run(dir / "M07_wet.h5", s);
  const RunData r = read_run((dir / "M07_wet.h5").string());
  EXPECT_EQ(r.name, "M07_wet");
  EXPECT_EQ(r.condition, "wet");
  EXPECT_EQ(r.morphology, 7);
  EXPECT_DOUBLE_EQ(r.mean_sphericity, 0.85);
  EXPECT_NEAR(r.mean_diameter, 0.8e-3, 1e-18);
  ASSERT_EQ(r.grains(), 12u);
  ASSERT_EQ(r.frames(), 11u);
  EXPECT_DOUBLE_EQ(r.x(10, 5)[0], s.position[10][5][0]);
  EXPECT_DOUBLE_EQ(r.v(3, 2)[2], s.velocity[3][2][2]);
  EXPECT_EQ(r.energy_time.size(), 201u);
  EXPECT_DOUBLE_EQ(r.kinetic_energy_x[50], s.energy_x[50]);
  EXPECT_NEAR(r.g(), 9.81, 1e-15);

  // Without observables, eq. 37 from the frames' velocities.
  s.energy_time.clear();
  s.energy_x.clear();
  s.energy_z.clear();
  test::write_run(dir / "noobs.h5", s);
  const RunData q = read_run((dir / "noobs.h5").string());
  ASSERT_EQ(q.energy_time.size(), 11u);
  const double vx = 1.5 * 0.8e-3 / 0.1;
  EXPECT_NEAR(q.kinetic_energy_x[4], 0.5 * s.mass[0] * vx * vx, 1e-12 * s.mass[0] * vx * vx);
  EXPECT_EQ(q.kinetic_energy_x[10], 0.0);
}

// A column first settled behind its gate (scene.wall_release_time.gate): the analysis starts at
// the opening. Frames before it are dropped, times count from it, and displacements are measured
// from the column as it stood then. Exact by construction (1e-12: rounding of d-units).
TEST(RunFile, ACollapseIsMeasuredFromTheGatesOpening) {
  const fs::path dir = scratch("settled");
  const double d = 1e-3;
  test::SyntheticRun run = test::SyntheticRun::row(2, d);
  run.release_time = 0.2;
  std::vector<std::array<double, 3>> settled = run.position[0], moved;
  for (auto& x : settled) x[2] -= 0.25 * d;  // settling: a quarter diameter down, before the opening
  run.add_frame(0.1, settled);
  run.add_frame(0.2, settled);
  moved = settled;
  moved[1][0] += 2 * d;  // the collapse: one grain two diameters along x
  moved[1][2] -= 0.5 * d;
  run.add_frame(0.5, moved);
  run.energy_time = {0.0, 0.1, 0.2, 0.3, 0.5};
  run.energy_x = {0, 0, 0, 1e-9, 0};
  run.energy_z = {0, 5e-10, 0, 0, 0};
  test::write_run(dir / "M01_dry.h5", run);
  const RunData r = read_run((dir / "M01_dry.h5").string());
  EXPECT_DOUBLE_EQ(r.collapse_start, 0.2);
  ASSERT_EQ(r.frames(), 2u);
  EXPECT_NEAR(r.frame_time[0], 0.0, 1e-15);
  EXPECT_NEAR(r.frame_time[1], 0.3, 1e-15);
  ASSERT_EQ(r.energy_time.size(), 3u);
  EXPECT_NEAR(r.energy_time[1], 0.1, 1e-15);
  EXPECT_EQ(r.kinetic_energy_x[1], 1e-9);
  const RunSummary s = summarize(r);
  EXPECT_NEAR(s.x_disp, 1.0, 1e-12);   // (0 + 2) / 2, not counting the settling
  EXPECT_NEAR(s.z_disp, 0.25, 1e-12);  // (0 + 0.5) / 2
  EXPECT_EQ(read_run_header((dir / "M01_dry.h5").string()).frames(), 2u);

  // A run that ends before its gate opens has no collapse to measure.
  test::SyntheticRun early = test::SyntheticRun::row(2, d);
  early.release_time = 0.2;
  early.add_frame(0.1, settled);
  test::write_run(dir / "early.h5", early);
  try {
    read_run((dir / "early.h5").string());
    ADD_FAILURE() << "a run that ends before the release was read";
  } catch (const SchemaError& e) {
    EXPECT_NE(std::string(e.what()).find("before its gate opens"), std::string::npos) << e.what();
  }
}

TEST(RunFile, WhatIsNotARunIsRefused) {
  const fs::path dir = scratch("refuse");
  // Another idem file.
  {
    h5::File f = h5::File::create((dir / "labels.h5").string());
    f.write_info({"idem/labels", "1.0", "test", "", ""});
    f.commit();
  }
  try {
    read_run((dir / "labels.h5").string());
    FAIL() << "no error";
  } catch (const SchemaError& e) {
    EXPECT_NE(std::string(e.what()).find("'idem/labels' but 'idem/run' is expected"), std::string::npos) << e.what();
  }
  // A run without frames, and one without /parameters.
  test::SyntheticRun empty = test::SyntheticRun::row(3, 1e-3);
  empty.times.clear();
  empty.position.clear();
  empty.velocity.clear();
  test::write_run(dir / "empty.h5", empty);
  try {
    read_run((dir / "empty.h5").string());
    FAIL() << "no error";
  } catch (const SchemaError& e) {
    EXPECT_NE(std::string(e.what()).find("no frames"), std::string::npos) << e.what();
  }
  test::SyntheticRun bare = test::SyntheticRun::row(3, 1e-3);
  bare.parameters = false;
  test::write_run(dir / "bare.h5", bare);
  EXPECT_THROW(read_run((dir / "bare.h5").string()), SchemaError);
  EXPECT_THROW(read_run((dir / "missing.h5").string()), IoError);

  // analyze checks every input first: a good run beside a bad one writes nothing.
  test::write_run(dir / "good.h5", block_run(0.9, 1, 0, 1e-3, "dry", 1));
  const fs::path results = dir / "results";
  EXPECT_THROW(analyze({(dir / "good.h5").string(), (dir / "empty.h5").string()}, results, AnalyzeOptions{}),
               SchemaError);
  EXPECT_FALSE(fs::exists(results));
}

TEST(Analyze, TablesFitsFiguresAndParaviewSeries) {
  const fs::path dir = scratch("end_to_end");
  // Three dry runs on the paper's law (one with another diameter), one wet run alone.
  const std::vector<double> S{0.7, 0.85, 1.0};
  std::vector<std::string> paths;
  for (size_t k = 0; k < S.size(); ++k) {
    const double x = kBeta * std::exp(kAlpha * S[k]);
    const double d = k == 1 ? 0.6e-3 : 0.85e-3;
    const int m = k == 0 ? 1 : k == 1 ? 10 : 20;
    const std::string name = cat("M", m < 10 ? "0" : "", m, "_dry.h5");
    test::write_run(dir / name, block_run(S[k], x, 0.5 + k, d, "dry", m));
    paths.push_back((dir / name).string());
  }
  test::write_run(dir / "M05_wet.h5", block_run(0.8, 0.7, 0.3, 0.85e-3, "wet", 5));
  paths.push_back((dir / "M05_wet.h5").string());

  AnalyzeOptions o;
  o.energy_rows = 21;  // 201 samples: every 10th, so t = T/2 (the peak) is a row
  const fs::path results = dir / "results";
  const AnalysisResult res = analyze(paths, results, o);

  const Csv runout = read_csv(results / "runout.csv");
  ASSERT_EQ(runout.rows.size(), 4u);
  for (const char* c : {"run", "morphology", "condition", "mean_sphericity", "mean_roundness", "friction", "x_disp",
                        "z_disp", "runout"})
    EXPECT_TRUE(runout.col.count(c)) << c;
  for (size_t k = 0; k < 3; ++k) {
    const double x = kBeta * std::exp(kAlpha * S[k]);
    EXPECT_EQ(runout.at(k, "condition"), "dry");
    EXPECT_NEAR(runout.num(k, "x_disp"), x, 1e-9 * x);
    EXPECT_NEAR(runout.num(k, "z_disp"), 0.5 + k, 1e-9);
    EXPECT_NEAR(runout.num(k, "runout"), x, 1e-9 * x);
    EXPECT_NEAR(runout.num(k, "ex_max"), 0.1 * x, 1e-9 * x);
    EXPECT_NEAR(runout.num(k, "ez_max"), 0.5, 1e-9);
    EXPECT_EQ(runout.at(k, "deposit_grains"), "12");
    // E_x = c sin²(π t/T) falls below 1 % of its peak for good after sin(π t/T) = 0.1, t = 0.968 T:
    // the first of the 201 samples past it is t = 0.97 T (194/200).
    const double d = k == 1 ? 0.6e-3 : 0.85e-3;
    const double t_end = 0.97 * 0.1 / std::sqrt(d / 9.81);
    EXPECT_NEAR(runout.num(k, "t_ex_end"), t_end, 1e-9 * t_end);  // 10 digits in the file
  }
  EXPECT_EQ(runout.at(0, "run"), "M01_dry");
  EXPECT_EQ(runout.at(3, "morphology"), "5");

  const Csv fit = read_csv(results / "fit.csv");
  ASSERT_EQ(fit.rows.size(), 2u);
  EXPECT_EQ(fit.at(0, "condition"), "dry");
  EXPECT_NEAR(fit.num(0, "alpha"), kAlpha, 1e-6);
  EXPECT_NEAR(fit.num(0, "beta"), kBeta, 1e-6 * kBeta);
  EXPECT_NEAR(fit.num(0, "r2"), 1.0, 1e-9);
  EXPECT_EQ(fit.at(0, "runs"), "3");
  EXPECT_EQ(fit.at(1, "condition"), "wet");
  EXPECT_EQ(fit.at(1, "alpha"), "nan");  // one wet run: no fit
  EXPECT_EQ(fit.at(1, "r2"), "nan");
  EXPECT_FALSE(res.fits.at("wet").ok);

  // energy.csv: at most 21 rows per run, in the paper's units; E_z peaks at 0.5 mgd at t = T/2.
  const Csv energy = read_csv(results / "energy.csv");
  std::map<std::string, int> rows;
  double ez_peak = 0, t_last = 0;
  for (size_t r = 0; r < energy.rows.size(); ++r) {
    ++rows[energy.at(r, "run")];
    if (energy.at(r, "run") == "M01_dry") {
      ez_peak = std::max(ez_peak, energy.num(r, "ez_star"));
      t_last = energy.num(r, "t_star");
    }
  }
  EXPECT_EQ(rows.size(), 4u);
  for (auto& [run, count] : rows) EXPECT_EQ(count, 21) << run;
  EXPECT_NEAR(ez_peak, 0.5, 1e-9);
  EXPECT_NEAR(t_last, 0.1 / std::sqrt(0.85e-3 / 9.81), 1e-9 * t_last);  // 10 digits in the file

  for (const char* png : {"trajectories_dry.png", "trajectories_wet.png", "snapshots_dry.png", "snapshots_wet.png",
                          "energy_dry.png", "energy_wet.png", "displacement.png", "energy_max.png"})
    EXPECT_TRUE(is_png(results / png)) << png;
  for (const char* run : {"M01_dry", "M10_dry", "M20_dry", "M05_wet"}) {
    EXPECT_TRUE(fs::exists(results / (std::string(run) + ".xdmf"))) << run;
    h5::File f = h5::File::open((results / (std::string(run) + ".paraview.h5")).string(), kParaviewSchema, 1);
    EXPECT_EQ(f.root().shape("frames/000010/position"), (std::vector<hsize_t>{12, 3}));
  }
  EXPECT_EQ(temporaries_in(results), 0u);
}

TEST(Analyze, DryAndWetOfOneMorphologySideBySide) {
  // M01 dry spreads 2 d, wet 3 d (as the paper finds for its most irregular members); M20's
  // runs differ in length: no pair.
  const fs::path dir = scratch("dry_vs_wet");
  test::write_run(dir / "M01_dry.h5", block_run(0.7, 2.0, 0.5, 0.85e-3, "dry", 1));
  test::write_run(dir / "M01_wet.h5", block_run(0.7, 3.0, 0.5, 0.85e-3, "wet", 1));
  test::write_run(dir / "M20_dry.h5", block_run(1.0, 5.0, 0.5, 0.85e-3, "dry", 20));
  // M20 wet runs twice as long: displacements grow with time, so it is not paired with the dry.
  test::SyntheticRun longer = block_run(1.0, 6.0, 0.5, 0.85e-3, "wet", 20);
  for (double& t : longer.times) t *= 2;
  test::write_run(dir / "M20_wet.h5", longer);
  const fs::path results = dir / "results";
  analyze({(dir / "M01_dry.h5").string(), (dir / "M01_wet.h5").string(), (dir / "M20_dry.h5").string(),
           (dir / "M20_wet.h5").string()},
          results, {});
  const Csv pairs = read_csv(results / "dry_vs_wet.csv");
  ASSERT_EQ(pairs.rows.size(), 1u);
  EXPECT_EQ(pairs.at(0, "morphology"), "1");
  EXPECT_NEAR(pairs.num(0, "x_disp_dry"), 2.0, 1e-9);
  EXPECT_NEAR(pairs.num(0, "x_disp_wet"), 3.0, 1e-9);
  EXPECT_EQ(pairs.at(0, "wet_exceeds_dry"), "1");
  EXPECT_NEAR(pairs.num(0, "t_ex_end_dry"), pairs.num(0, "t_ex_end_wet"), 1e-9);
  // Without a pair there is no table.
  const fs::path alone = dir / "alone";
  analyze({(dir / "M20_dry.h5").string()}, alone, {});
  EXPECT_FALSE(fs::exists(alone / "dry_vs_wet.csv"));
}

// analyze.keys: each run's value of a setting, read from its configuration, labels its row and
// splits the fits and the pairs. Two families of three dry runs on two laws (damping 0: the
// paper's; damping 20: half the displacement), and a wet run for M01 of each: each family's fit
// recovers its own law exactly, and each wet run pairs with the dry run of its own damping.
TEST(Analyze, KeysSplitTheFitsAndPairsAndBecomeColumns) {
  const fs::path dir = scratch("keys");
  const std::vector<double> S{0.7, 0.85, 1.0};
  std::vector<std::string> paths;
  for (double damping : {0.0, 20.0}) {
    const std::string folder = damping == 0 ? "g0" : "g20";
    fs::create_directories(dir / folder);
    const std::string config = cat("simulate:\n  safety: 0.5\nscene:\n  material:\n    global_damping: ", damping,
                                   "\n    friction: 0.5\n");
    for (size_t k = 0; k < S.size(); ++k) {
      const double x = (damping == 0 ? 1.0 : 0.5) * kBeta * std::exp(kAlpha * S[k]);
      const int m = k == 0 ? 1 : k == 1 ? 10 : 20;
      test::SyntheticRun r = block_run(S[k], x, 0.5, 0.85e-3, "dry", m);
      r.config = config;
      r.overrides = {cat("scene.material.global_damping: ", damping, " (assembly: 20)")};
      const fs::path path = dir / folder / cat("M", m < 10 ? "0" : "", m, "_dry.h5");
      test::write_run(path, r);
      paths.push_back(path.string());
    }
    test::SyntheticRun w = block_run(S[0], damping == 0 ? 4.0 : 1.0, 0.5, 0.85e-3, "wet", 1);
    w.config = config;
    w.overrides = {cat("scene.material.global_damping: ", damping, " (assembly: 20)")};
    test::write_run(dir / folder / "M01_wet.h5", w);
    paths.push_back((dir / folder / "M01_wet.h5").string());
  }
  AnalyzeOptions o;
  o.paraview = false;
  o.keys = {"scene.material.global_damping", "simulate.safety", "scene.material.friction"};
  const AnalysisResult res = analyze(paths, dir / "results", o);

  const Csv runout = read_csv(dir / "results" / "runout.csv");
  ASSERT_EQ(runout.rows.size(), 8u);
  EXPECT_EQ(runout.col.at("scene.material.friction"), runout.rows[0].size() - 1);  // the keys come last
  EXPECT_EQ(runout.at(0, "scene.material.global_damping"), "0");
  EXPECT_EQ(runout.at(4, "scene.material.global_damping"), "20");
  EXPECT_EQ(runout.at(4, "simulate.safety"), "0.5");
  // friction was not overridden: the assembly's own value acted, and the column says so.
  EXPECT_EQ(runout.at(0, "scene.material.friction"), "assembly");

  const Csv fit = read_csv(dir / "results" / "fit.csv");
  ASSERT_EQ(fit.rows.size(), 4u);  // dry and wet for each damping
  for (size_t r = 0; r < 4; ++r) {
    if (fit.at(r, "condition") != "dry") continue;
    const double scale = fit.at(r, "scene.material.global_damping") == "0" ? 1.0 : 0.5;
    EXPECT_NEAR(fit.num(r, "alpha"), kAlpha, 1e-6) << r;
    EXPECT_NEAR(fit.num(r, "beta"), scale * kBeta, 1e-6 * kBeta) << r;
    EXPECT_EQ(fit.at(r, "runs"), "3");
  }
  EXPECT_TRUE(res.fits.at("dry, global_damping=0, safety=0.5, friction=assembly").ok);
  EXPECT_FALSE(res.fits.at("wet, global_damping=20, safety=0.5, friction=assembly").ok);  // one run

  const Csv pairs = read_csv(dir / "results" / "dry_vs_wet.csv");
  ASSERT_EQ(pairs.rows.size(), 2u);
  for (size_t r = 0; r < 2; ++r) {
    const bool zero = pairs.at(r, "scene.material.global_damping") == "0";
    EXPECT_NEAR(pairs.num(r, "x_disp_dry"), (zero ? 1.0 : 0.5) * kBeta * std::exp(kAlpha * S[0]), 1e-9);
    EXPECT_NEAR(pairs.num(r, "x_disp_wet"), zero ? 4.0 : 1.0, 1e-9);
  }
  // Figures per group, named by the group's values.
  EXPECT_TRUE(is_png(dir / "results" / "trajectories_dry_global_damping-0_safety-0.5_friction-assembly.png"));
  EXPECT_TRUE(is_png(dir / "results" / "displacement.png"));

  // A key no run has is refused, naming it; a malformed key too.
  AnalyzeOptions bad = o;
  bad.keys = {"scene.material.global_dampin"};
  try {
    analyze(paths, dir / "bad", bad);
    ADD_FAILURE() << "a key no run has was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("global_dampin"), std::string::npos) << e.what();
  }
  bad.keys = {"friction"};
  EXPECT_THROW(analyze(paths, dir / "bad", bad), ConfigError);
}

TEST(Analyze, SameFileNamesInTwoFoldersGetDistinctNames) {
  const fs::path dir = scratch("names");
  fs::create_directories(dir / "old");
  fs::create_directories(dir / "new");
  test::write_run(dir / "old" / "M01_dry.h5", block_run(0.8, 1.0, 0, 1e-3, "dry", 1));
  test::write_run(dir / "new" / "M01_dry.h5", block_run(0.8, 2.0, 0, 1e-3, "dry", 1));
  AnalyzeOptions o;
  o.plots = false;
  const auto res = analyze({(dir / "old" / "M01_dry.h5").string(), (dir / "new" / "M01_dry.h5").string()},
                           dir / "results", o);
  ASSERT_EQ(res.runs.size(), 2u);
  EXPECT_EQ(res.runs[0].name, "old_M01_dry");
  EXPECT_EQ(res.runs[1].name, "new_M01_dry");
  EXPECT_TRUE(fs::exists(dir / "results" / "old_M01_dry.xdmf"));
  EXPECT_FALSE(fs::exists(dir / "results" / "displacement.png"));
  // Both runs have the same sphericity: the fit says so instead of inventing an alpha.
  EXPECT_FALSE(res.fits.at("dry").ok);
}

TEST(Paraview, XdmfNamesEveryFrameAndItsDataFile) {
  test::SyntheticRun s = block_run(0.9, 1, 0, 1e-3, "dry", 1);
  const fs::path dir = scratch("xdmf");
  test::write_run(dir / "r.h5", s);
  const RunData r = read_run((dir / "r.h5").string());
  const std::string x = run_xdmf(r, "r.paraview.h5");
  size_t grids = 0;
  for (size_t p = x.find("GridType=\"Uniform\""); p != std::string::npos; p = x.find("GridType=\"Uniform\"", p + 1))
    ++grids;
  EXPECT_EQ(grids, 11u);
  EXPECT_NE(x.find("<Time Value=\"0.10000000000000001\"/>"), std::string::npos);
  EXPECT_NE(x.find("r.paraview.h5:/frames/000010/position"), std::string::npos);
  EXPECT_NE(x.find("TopologyType=\"Polyvertex\" NumberOfElements=\"12\""), std::string::npos);
}

TEST(Analyze, ScenesWithoutSphericityOrGravityStillGiveTheirTables) {
  // A scene run (morphology 0, sphericity unknown: -1 in the file) without gravity: the
  // displacements are measured, the units of time and energy are undefined (nan), no fit, no
  // energy figure and no sphericity figures are made, and nothing fails.
  const fs::path dir = scratch("scene");
  test::SyntheticRun s = block_run(0.9, 2.0, 0.0, 1e-3, "dry", 0);
  s.sphericity = -1;
  s.gravity = {0, 0, 0};
  test::write_run(dir / "scene.h5", s);
  const auto res = analyze({(dir / "scene.h5").string()}, dir / "results", AnalyzeOptions{});
  ASSERT_EQ(res.runs.size(), 1u);
  EXPECT_NEAR(res.runs[0].x_disp, 2.0, 1e-12);
  EXPECT_TRUE(std::isnan(res.runs[0].mean_sphericity));
  EXPECT_TRUE(std::isnan(res.runs[0].ex_max));
  EXPECT_FALSE(res.fits.at("dry").ok);
  const Csv runout = read_csv(dir / "results" / "runout.csv");
  EXPECT_EQ(runout.at(0, "mean_sphericity"), "nan");
  EXPECT_EQ(runout.at(0, "morphology"), "0");
  EXPECT_TRUE(is_png(dir / "results" / "trajectories_dry.png"));
  EXPECT_FALSE(fs::exists(dir / "results" / "energy_dry.png"));  // no units without gravity
  EXPECT_FALSE(fs::exists(dir / "results" / "displacement.png"));
}
