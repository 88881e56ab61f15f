// bench_coupling: the resolved CFD-iDEM coupling's time against error and its stability stress
// (bench/README.md; issue 7, CFD-iDEM validation and benchmarks). Library only: every
// grain is a level set from levelset::make_sphere, as scenes make their spheres; every run of
// free grains is the coupled loop the simulate tool runs (coupling::CoupledRun: the fluid step
// over whole DEM steps of dem::Runner, with both halves' self-checks), and a run of held grains
// only advances the fluid around them (coupling::FluidCoupling). Not a test:
// bench/coupling_bench.sh drives it. CSV on stdout, the header line with --header; progress on
// stderr.
//
//   bench_coupling settling [--cells "4 6 8"] [--dt-factors "1 0.5"] [--substeps "auto 1000"]
//                           [--inertia "1"] [--imposition threshold] [--end-time 0.2] [--viscosity 5.2e-5] [--quick]
//                           [--header] [--threads 1]
//       One sphere settling from rest, the case of CoupledStepSlow.SettlingSphereReachesSchiller
//       NaumannWithWallCorrection (tests/unit/coupling/test_coupled_step_slow.cpp): d = 1 mm,
//       ρ_s/ρ_f = 1.5, ν = --viscosity m²/s (5.2e-5: Schiller–Naumann Re∞ = 0.098; 1.539e-5: Re∞ = 1,
//       where the Stokes wall factor overstates the walls: the test's header), a closed box
//       8 d × 8 d × 16 d, released at 70 % of its height a fraction of a cell off the grid's
//       symmetry, end-time seconds. The terminal velocity is the mean of −v_z over the second half
//       of the run. Reference: Schiller–Naumann's U∞ divided by the Haberman & Sayre wall factor
//       of a tube of the box's cross-section area (K = 1.299; ±2 % for the shape of the
//       cross-section, ~1 % for the correlation at Re 0.1: the test's header). One row per combination of
//       the lists: fluid cells per diameter; dt factor (every fluid step is at most the coupled
//       stable step, FluidCoupling::stable_time_step, times the factor, in whole DEM steps; a
//       factor above 1 leaves "auto" at the stable step itself); DEM steps per fluid step
//       (coupling.dem_substeps; "auto": the DEM's automatic step, and as many of them as the
//       bound allows; a number N: that many, of a DEM step (simulate.time_step) the N-th of the
//       bound at t = 0, fewer when the bound later shrinks); and the internal-inertia term
//       (coupling.internal_inertia: 1 rigid, the default; 2 fluid, Kempe & Fröhlich's face sum;
//       0 off, with min_density_ratio lowered to 0.4 so that 1.5 is admitted — the terminal
//       velocity does not depend on that term in the continuum, where it is ρ_f V dv/dt).
//       --quick: 4 and 6 cells per diameter, factor 1, auto sub-steps, 0.02 s (a check that the
//       whole path runs, for CI; its velocities are far from terminal). Columns:
//         cells_per_diameter,imposition,dt_factor,dem_substeps,fluid_steps,wall_seconds,
//         seconds_per_step,terminal_velocity,reference_velocity,relative_error,internal_inertia,
//         reynolds,drift,mean_dem_substeps,cells,status
//       dem_substeps: "auto" or the fixed count; mean_dem_substeps: what was taken; drift: the
//       relative change of −v_z over the last fifth (not yet terminal when large); reynolds: of
//       the terminal velocity; cells: fluid cells in the box; status: ok, or the self-check's
//       message (commas removed).
//
//   bench_coupling wake [--reynolds "100 200"] [--cells "8"] [--thresholds "0.15 0.5"] [--spacings "0"]
//                       [--end-d 18] [--quick] [--header] [--threads 1]
//       A sphere held fixed (d = 1 mm, ν = 1e-6 m²/s) in a uniform stream U = Re ν/d along −z:
//       the inflow a wall at z+ moving at (0, 0, −U), an outlet at z−, x and y periodic (the sphere
//       and its images 8 d apart: 1.2 % of the cross-section), box 8 d × 8 d × 24 d, the centre 8 d
//       below the inflow on a cell centre, the fluid started at −U everywhere, explicit diffusion,
//       the automatic step, run to end-d diameters of flow (U t/d). The regime of the DKT spheres
//       (Re 100–250) and of the wet collapse's grains, where the Stokes-calibrated staircase
//       (coupling.threshold) is checked on a steady flow: the drag coefficient of the last step,
//       C_d = −F_z/(½ ρ U² π d²/4), against Schiller–Naumann's (drag_laws.hpp, ±5 % or so), and the
//       standing eddy's length behind the rear, L/d (the first zero of w on the axis below the sphere,
//       linear between cell centres), to compare with the published steady-wake lengths (about 0.9 d
//       at Re 100 and 1.4 d at Re 200: Taneda 1956, Johnson & Patel 1999).
//       --spacings: 0 for the one sphere; s > 0 puts a second fixed sphere s diameters (centre to
//       centre) downstream on the axis, the tandem pair whose trailing sphere sits in the leader's
//       wake (the drafting of the DKT), and the row adds its C_d and its ratio to the leader's; the
//       eddy's length is then the one behind the trailing sphere.
//       drift: the relative change of C_d over the last fifth of the run (steady when small).
//       --quick: Re 100, 8 cells per diameter, threshold 0.15, 2 d of flow (the path runs; far
//       from steady). Columns:
//         reynolds,cells_per_diameter,threshold,spacing_d,fluid_steps,wall_seconds,seconds_per_step,
//         drag_coefficient,reference_drag_coefficient,relative_error,recirculation_length_d,
//         max_reverse_velocity_u,drift,trailing_drag_coefficient,trailing_drag_ratio,cells,status
//
//   bench_coupling stress [--ratios "..."] [--cfl "..."] [--dt-multiples "..."]
//                         [--dem-factors "..."] [--steps 200] [--header] [--threads 1]
//       Every knob pushed to and past its limit, one row per value; the point is that every
//       failure is caught by a self-check with a message (ConfigError or NumericalError), never
//       a non-finite state written silently: after a run that ends without an exception the
//       state is checked, and a non-finite one is reported as "SILENT_NAN". Scenes (d = 1 mm,
//       ρ_f = 1000 kg/m³, ν = 1e-6 m²/s, 8 cells per diameter, box 6 d on each side):
//         density_ratio        a sphere released from rest in fluid at rest (the box's faces are
//                              DEM walls too, so that a sphere that sinks or rises comes to rest
//                              on one), ρ_s/ρ_f = each of --ratios (2.5 … 0.3),
//                              coupling.min_density_ratio lowered to 0.01 so that none is
//                              refused, automatic step, --steps steps. The added mass acts one
//                              step late (coupled_step.hpp, Stability): the bound is ρ_s/ρ_f ≈
//                              C_m (0.5 for a sphere, ~0.56 discretely at 8 cells/d).
//         density_ratio_guard  the same at 0.6 with the default min_density_ratio (0.95): the
//                              constructor's refusal.
//         fluid_cfl            a sphere held in place (fixed) in a stream of 0.2 m/s along a
//                              periodic x (Re 200), fluid.cfl = each of --cfl (0.5 … 1.7, the
//                              largest the configuration accepts), automatic step.
//         dt_multiple          the same stream at the default cfl 0.8, the step fixed at each of
//                              --dt-multiples times the automatic one (CFL up to ~6): the fluid's
//                              courant_limit (1.8) is what should stop it.
//         dt_multiple_no_courant_limit
//                              the same with fluid.courant_limit = 1e9: the other checks (the
//                              load's size, non-finite fields) must catch what follows.
//         dem_step_per_critical
//                              a sphere (ρ_s/ρ_f = 2.5) resting on a DEM floor at the box's bottom,
//                              in fluid at rest, the DEM step (simulate.time_step) each of
//                              --dem-factors times its critical step 2/ω, with
//                              simulate.force_time_step (DemSettings::force_time_step) true, and
//                              coupling.dem_substeps fixed at the whole DEM steps within the first
//                              automatic fluid step (at least one). The critical step assumes 4
//                              contact nodes on both grains of a pair (dem/timestep.hpp); a sphere
//                              on a wall engages about one node, on its side only, so the true
//                              limit lies a few times higher.
//         dem_substeps_refused the same at 2× the critical step without force_time_step: the
//                              ConfigError of dem::Runner's constructor.
//       Columns:
//         knob,value,outcome,steps_run,time_step_s,max_grain_speed_m_s,max_fluid_speed_m_s,
//         wall_seconds
//       outcome: "ok", or "caught: TYPE: " and the first 100 characters of the message (after
//       FluidCoupling's "coupling: step N (t = …): " prefix) with its commas removed, or
//       "SILENT_NAN"; time_step_s: the fluid step of the first step (the automatic one, or its
//       multiple; empty when a free run stopped inside its first step); the speeds: the largest
//       over the steps run.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "dem_bench_common.hpp"
#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/parallel.hpp"
#include "idem/core/strings.hpp"
#include "idem/core/timer.hpp"
#include "idem/coupling/coupled_run.hpp"
#include "idem/coupling/coupled_step.hpp"
#include "idem/coupling/drag_laws.hpp"
#include "idem/dem/scene.hpp"
#include "idem/levelset/grain_shape.hpp"

using namespace idem;
using namespace idem::bench;
using idem::coupling::CoupledRun;
using idem::coupling::CouplingOptions;
using idem::coupling::FluidCoupling;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kD = 1e-3;  // m, the sphere's diameter in every scene

// ------------------------------------------------------------------------------ references

// The references (Schiller–Naumann, Haberman–Sayre): idem/coupling/drag_laws.hpp.

// ------------------------------------------------------------------------------ scenes

// A closed box of `box_d` diameters (no-slip walls), `cells` per diameter, at rest.
cfd::FluidOptions fluid_box(const Eigen::Vector3d& box_d, double cells, double nu) {
  cfd::FluidOptions o;
  o.density = 1000;
  o.kinematic_viscosity = nu;
  for (int a = 0; a < 3; ++a) {
    o.grid.lo[a] = 0;
    o.grid.hi[a] = box_d[a] * kD;
    o.grid.cells[a] = static_cast<int>(std::lround(box_d[a] * cells));
  }
  o.gravity = {0, 0, -9.81};
  return o;
}

// One level-set sphere of diameter kD (make_sphere: 20 voxels per diameter, nodes d/10 apart,
// its exact volume held) at `centre`, turned off the grid's axes; no global damping.
dem::System one_sphere(double density, const Eigen::Vector3d& centre) {
  dem::System sys;
  sys.shapes.push_back(dem::to_dem_shape("sphere", levelset::make_sphere(0.5 * kD, 20, 0.1 * kD)));
  dem::Grain g;
  g.shape = 0;
  g.position = centre;
  g.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  sys.grains.push_back(g);
  sys.gravity = Eigen::Vector3d(0, 0, -9.81);
  sys.material.density = density;
  sys.material.global_damping = 0;
  sys.assign_mass_properties();
  for (auto& gr : sys.grains) gr.update_derived();
  return sys;
}

// The box's six faces as DEM walls too (the fluid's no-slip does not stop a grain that reaches
// a face; FluidCoupling stops the run when a centre leaves the box).
void add_box_walls(dem::System& sys, const Eigen::Vector3d& box) {
  const std::vector<dem::Wall> walls = dem::box_walls(Eigen::Vector3d::Zero(), box);
  sys.walls.insert(sys.walls.end(), walls.begin(), walls.end());
}

// A message as one CSV field: without the "coupling: step N (t = …, Δt = …): " that
// FluidCoupling puts before every message of a fluid step (the row's steps_run says as much), commas removed (field() also
// turns newlines and quotes into ';'), cut after `n` characters (UTF-8 code points, so that no
// character is split).
std::string short_message(std::string what, std::size_t n = 100) {
  const std::string prefix = "coupling: step ";
  if (what.rfind(prefix, 0) == 0) {
    const std::size_t end = what.find("): ");
    if (end != std::string::npos) what = what.substr(end + 3);
  }
  std::string s;
  for (char c : what)
    if (c != ',') s += c;
  s = field(s);
  std::size_t count = 0, i = 0;
  for (; i < s.size() && count < n; ++count) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    i += c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : 4;
  }
  return s.substr(0, std::min(i, s.size()));
}

// The settings of a coupled run of `fluid` and `options` from t = 0 to end_time (s), the DEM's
// step automatic, a grain frame every twentieth of the run (kept in memory, never written).
coupling::WetRunSettings wet_settings(const cfd::FluidOptions& fluid, const CouplingOptions& options, double end_time) {
  coupling::WetRunSettings s;
  s.time.end_time = end_time;
  s.time.output_interval = end_time / 20;
  s.fluid = fluid;
  s.coupling = options;
  return s;
}

// ------------------------------------------------------------------------------ settling

int cmd_settling(const Args& a) {
  const bool quick = a.has("quick");
  const auto cells_list = a.list("cells", quick ? "4 6" : "4 6 8");
  const auto factors = a.list("dt-factors", quick ? "1" : "1 0.5");
  const auto inertia_list = a.list("inertia", "1");
  const double end_time = a.num("end-time", quick ? 0.02 : 0.2);
  const double nu = a.num("viscosity", 5.2e-5);
  if (!(nu > 0)) throw UsageError(cat("--viscosity: expected a positive kinematic viscosity (m²/s), got ", nu));
  std::vector<std::string> substeps;
  {
    std::string s = a.str("substeps", quick ? "auto" : "auto 1000");
    std::replace(s.begin(), s.end(), ',', ' ');
    std::istringstream in(s);
    for (std::string w; in >> w;) {
      if (w != "auto" && (w.find_first_not_of("0123456789") != std::string::npos || std::stol(w) < 1))
        throw UsageError(cat("--substeps: expected auto or a positive whole number, got ", w));
      substeps.push_back(w);
    }
  }
  const coupling::Imposition rule = coupling::parse_imposition(a.str("imposition", "threshold"), "--imposition");
  if (a.has("header"))
    std::printf(
        "cells_per_diameter,imposition,dt_factor,dem_substeps,fluid_steps,wall_seconds,seconds_per_step,"
        "terminal_velocity,reference_velocity,relative_error,internal_inertia,reynolds,drift,mean_dem_substeps,cells,"
        "status\n");
  const double ratio = 1.5;
  const Eigen::Vector3d box_d(8, 8, 16);
  const double u_inf = coupling::schiller_naumann_terminal(kD, ratio, nu, 9.81);
  const double reference = u_inf / coupling::haberman_sayre(kD * std::sqrt(kPi) / (2 * box_d.x() * kD));
  for (double cells : cells_list)
    for (double factor : factors)
      for (const std::string& sub : substeps)
        for (double inertia : inertia_list) {
          const double h = kD / cells;
          // 70 % up the box (the slow test's release point), a fraction of a cell off the
          // grid's symmetry.
          const Eigen::Vector3d centre =
              Eigen::Vector3d(0.5, 0.5, 0.7).cwiseProduct(box_d) * kD + Eigen::Vector3d(0.31, -0.17, 0.23) * h;
          dem::System sys = one_sphere(ratio * 1000, centre);
          cfd::FluidOptions fluid = fluid_box(box_d, cells, nu);
          fluid.viscous_scheme = "explicit";  // as every coupling validation (the test's header)
          CouplingOptions options;
          options.imposition = rule;
          using Inertia = CouplingOptions::InternalInertia;
          options.internal_inertia = inertia == 0 ? Inertia::kOff : inertia == 2 ? Inertia::kFluid : Inertia::kRigid;
          if (inertia == 0) options.min_density_ratio = 0.4;
          std::string status = "ok";
          std::vector<double> t, v;
          long substeps_taken = 0;
          Timer timer;
          try {
            coupling::WetRunSettings settings = wet_settings(fluid, options, end_time);
            if (sub != "auto") {  // N DEM steps of the N-th of the first fluid step's bound
              const int n = std::stoi(sub);
              dem::System probe_system = sys;
              const FluidCoupling probe(probe_system, fluid, options);
              settings.coupling.dem_substeps = n;
              settings.time.time_step = factor * probe.stable_time_step() / n;
            }
            CoupledRun run(sys, settings);
            while (!run.done()) {
              const coupling::CoupledStepInfo info = run.step(factor * run.coupling().stable_time_step());
              substeps_taken += info.dem_substeps;
              t.push_back(run.time());
              v.push_back(-sys.grains[0].velocity.z());
            }
          } catch (const Error& e) {
            status = short_message(e.what());
          }
          const double wall = timer.seconds();
          double sum = 0, at80 = NAN;
          int count = 0;
          for (std::size_t i = 0; i < v.size(); ++i) {
            if (t[i] >= 0.5 * end_time) {
              sum += v[i];
              ++count;
            }
            if (t[i] <= 0.8 * end_time) at80 = v[i];
          }
          const double terminal = status == "ok" && count ? sum / count : NAN;
          const double drift = status == "ok" && !v.empty() ? (v.back() - at80) / v.back() : NAN;
          const long steps = static_cast<long>(v.size());
          std::printf("%g,%s,%g,%s,%ld,%s,%s,%s,%s,%s,%d,%s,%s,%s,%d,%s\n", cells, coupling::imposition_name(rule), factor,
                      sub.c_str(), steps, num(wall, 4).c_str(), num(steps ? wall / steps : NAN, 4).c_str(),
                      num(terminal).c_str(), num(reference).c_str(), num(terminal / reference - 1, 4).c_str(),
                      static_cast<int>(inertia), num(terminal * kD / nu, 4).c_str(), num(drift, 3).c_str(),
                      num(steps ? static_cast<double>(substeps_taken) / steps : NAN, 4).c_str(),
                      fluid.grid.cells[0] * fluid.grid.cells[1] * fluid.grid.cells[2], status.c_str());
          std::fflush(stdout);
          std::fprintf(stderr, "bench_coupling settling: %g cells/d, dt x %g, substeps %s, inertia %g: %.1f s, %s\n",
                       cells, factor, sub.c_str(), inertia, wall, status.substr(0, 60).c_str());
        }
  return 0;
}

// ------------------------------------------------------------------------------ wake

int cmd_wake(const Args& a) {
  const bool quick = a.has("quick");
  const auto re_list = a.list("reynolds", quick ? "100" : "100 200");
  const auto cells_list = a.list("cells", "8");
  const auto thresholds = a.list("thresholds", quick ? "0.15" : "0.15 0.5");
  const auto spacings = a.list("spacings", "0");
  const double end_d = a.num("end-d", quick ? 2 : 18);
  if (!(end_d > 0)) throw UsageError(cat("--end-d: expected a positive number of diameters, got ", end_d));
  if (a.has("header"))
    std::printf(
        "reynolds,cells_per_diameter,threshold,spacing_d,fluid_steps,wall_seconds,seconds_per_step,drag_coefficient,"
        "reference_drag_coefficient,relative_error,recirculation_length_d,max_reverse_velocity_u,drift,"
        "trailing_drag_coefficient,trailing_drag_ratio,cells,status\n");
  const double nu = 1e-6;
  const Eigen::Vector3d box_d(8, 8, 24);
  for (double re : re_list)
    for (double cells : cells_list)
      for (double threshold : thresholds)
      for (double spacing : spacings) {
        if (!(spacing == 0 || (spacing >= 1.05 && spacing <= 12)))
          throw UsageError(cat("--spacings: expected 0 or 1.05 to 12 diameters, got ", spacing));
        if (!(re > 0)) throw UsageError(cat("--reynolds: expected positive values, got ", re));
        const double U = re * nu / kD, h = kD / cells;
        cfd::FluidOptions fluid = fluid_box(box_d, cells, nu);
        for (int f = 0; f < 4; ++f) fluid.boundaries[f].type = cfd::BoundaryType::kPeriodic;
        fluid.boundaries[cfd::face_index(2, 1)].velocity = {0, 0, -U};  // a wall: the inflow
        fluid.boundaries[cfd::face_index(2, 0)].type = cfd::BoundaryType::kOutlet;
        fluid.initial_velocity = {0, 0, -U};
        fluid.viscous_scheme = "explicit";
        fluid.gravity = {0, 0, 0};
        const int ic = fluid.grid.cells[0] / 2, jc = fluid.grid.cells[1] / 2;
        const int kc = fluid.grid.cells[2] - static_cast<int>(std::lround(8 * cells));
        const Eigen::Vector3d centre((ic + 0.5) * h, (jc + 0.5) * h, (kc + 0.5) * h);
        dem::System sys = one_sphere(2500, centre);
        sys.gravity = Eigen::Vector3d::Zero();
        if (spacing > 0) {  // the trailing sphere, on the axis downstream (−z)
          sys.grains.push_back(sys.grains[0]);
          sys.grains[1].position.z() -= spacing * kD;
          sys.assign_mass_properties();
          for (auto& gr : sys.grains) gr.update_derived();
        }
        for (auto& gr : sys.grains) gr.fixed = true;
        const Eigen::Vector3d rear_centre = sys.grains.back().position;
        CouplingOptions options;
        options.threshold = threshold;
        std::string status = "ok";
        std::vector<double> t, cd;
        double cd_rear = NAN;  // the trailing sphere's C_d at the last step (the lone sphere's own if spacing 0)
        double length = NAN, reverse = NAN;
        const double q = 0.5 * fluid.density * U * U * kPi * kD * kD / 4, end = end_d * kD / U;
        Timer timer;
        try {
          FluidCoupling coupled(sys, fluid, options);  // held: only the fluid advances
          // Whole automatic steps only: each stage's projection moves the held faces and the next
          // imposition takes that back, so a step's exchange holds the previous step's last-stage
          // pressure impulse (α₃ Δt_{n−1} ∇p) in place of its own; a last step cut short to land on
          // `end` would misreport the load by the ratio of the two steps.
          while (coupled.time() < end) {
            coupled.advance_fluid(coupled.stable_time_step());
            t.push_back(coupled.time());
            cd.push_back(-coupled.loads().at(0).total().force.z() / q);
            cd_rear = -coupled.loads().back().total().force.z() / q;
          }
          std::vector<double> vel;
          coupled.fluid().cell_velocities(vel);
          const int nx = fluid.grid.cells[0], ny = fluid.grid.cells[1];
          auto w = [&](int k) { return vel[((static_cast<std::size_t>(k) * ny + jc) * nx + ic) * 3 + 2]; };
          const int k_rear = static_cast<int>(std::floor((rear_centre.z() - 0.5 * kD) / h));
          reverse = 0;
          for (int k = k_rear; k > 0 && !std::isfinite(length); --k) {
            reverse = std::max(reverse, w(k) / U);
            if (w(k) > 0 && w(k - 1) <= 0) {
              const double z = (k + 0.5) * h - h * w(k) / (w(k) - w(k - 1));
              length = (rear_centre.z() - 0.5 * kD - z) / kD;
            }
          }
          if (!std::isfinite(length)) length = 0;  // no reverse flow on the axis
        } catch (const Error& e) {
          status = short_message(e.what());
        }
        const double wall = timer.seconds();
        double at80 = NAN;
        for (std::size_t i = 0; i < t.size(); ++i)
          if (t[i] <= 0.8 * end) at80 = cd[i];
        const double last = status == "ok" && !cd.empty() ? cd.back() : NAN;
        const double trailing = spacing > 0 && status == "ok" ? cd_rear : NAN;
        const double reference = coupling::schiller_naumann_cd(re);
        const long steps = static_cast<long>(t.size());
        std::printf("%g,%g,%g,%g,%ld,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%d,%s\n", re, cells, threshold, spacing, steps,
                    num(wall, 4).c_str(),
                    num(steps ? wall / steps : NAN, 4).c_str(), num(last, 5).c_str(), num(reference, 5).c_str(),
                    num(last / reference - 1, 4).c_str(), num(length, 4).c_str(), num(reverse, 3).c_str(),
                    num((last - at80) / last, 3).c_str(), num(trailing, 5).c_str(), num(trailing / last, 4).c_str(),
                    fluid.grid.cells[0] * fluid.grid.cells[1] * fluid.grid.cells[2], status.c_str());
        std::fflush(stdout);
        std::fprintf(stderr, "bench_coupling wake: Re %g, %g cells/d, threshold %g, spacing %g d: %.1f s, %s\n", re,
                     cells, threshold, spacing, wall, status.substr(0, 60).c_str());
      }
  return 0;
}

// ------------------------------------------------------------------------------ stress

struct StressResult {
  std::string outcome = "ok";
  long steps = 0;
  double dt = NAN;
  double max_grain = 0, max_fluid = 0;
  double seconds = 0;
};

bool state_finite(const dem::System& sys, const FluidCoupling& c) {
  for (const auto& g : sys.grains)
    if (!g.position.allFinite() || !g.velocity.allFinite() || !g.body_momentum.allFinite() ||
        !g.external_force.allFinite())
      return false;
  return std::isfinite(c.fluid().max_velocity());
}

// `body` builds its run inside the try (its refusals are outcomes too) and steps it, recording
// into the result; a self-check's exception becomes the outcome.
StressResult stress_outcome(const std::function<void(StressResult&)>& body) {
  StressResult r;
  Timer timer;
  try {
    body(r);
  } catch (const NumericalError& e) {
    r.outcome = "caught: NumericalError: " + short_message(e.what());
  } catch (const ConfigError& e) {
    r.outcome = "caught: ConfigError: " + short_message(e.what());
  }
  r.seconds = timer.seconds();
  return r;
}

// `steps` steps of the coupled loop with `settings` (each fluid step as the settings make it).
StressResult stress_run(dem::System& sys, const coupling::WetRunSettings& settings, long steps) {
  return stress_outcome([&](StressResult& r) {
    CoupledRun run(sys, settings);
    for (long n = 0; n < steps && !run.done(); ++n) {
      const coupling::CoupledStepInfo info = run.step();
      if (n == 0) r.dt = info.dt;
      ++r.steps;
      for (const auto& g : sys.grains) r.max_grain = std::max(r.max_grain, g.velocity.norm());
      r.max_fluid = std::max(r.max_fluid, run.coupling().fluid().max_velocity());
    }
    if (!state_finite(sys, run.coupling())) r.outcome = "SILENT_NAN";
  });
}

// `steps` fluid steps of `dt_of(coupling)` around grains held in place (no DEM).
StressResult stress_held(dem::System& sys, const cfd::FluidOptions& fluid, const CouplingOptions& options, long steps,
                         const std::function<double(FluidCoupling&)>& dt_of) {
  return stress_outcome([&](StressResult& r) {
    FluidCoupling coupled(sys, fluid, options);
    for (long n = 0; n < steps; ++n) {
      const double dt = dt_of(coupled);
      if (n == 0) r.dt = dt;
      coupled.advance_fluid(dt);
      ++r.steps;
      for (const auto& g : sys.grains) r.max_grain = std::max(r.max_grain, g.velocity.norm());
      r.max_fluid = std::max(r.max_fluid, coupled.fluid().max_velocity());
    }
    if (!state_finite(sys, coupled)) r.outcome = "SILENT_NAN";
  });
}

void print_row(const char* knob, double value, const StressResult& r) {
  std::printf("%s,%g,%s,%ld,%s,%s,%s,%s\n", knob, value, r.outcome.c_str(), r.steps, num(r.dt).c_str(),
              num(r.max_grain, 4).c_str(), num(r.max_fluid, 4).c_str(), num(r.seconds, 4).c_str());
  std::fflush(stdout);
  std::fprintf(stderr, "bench_coupling stress: %s %g: %s\n", knob, value, r.outcome.substr(0, 70).c_str());
}

int cmd_stress(const Args& a) {
  const long steps = a.integer("steps", 200);
  const double cells = 8, nu = 1e-6;
  const Eigen::Vector3d box_d(6, 6, 6);
  const double h = kD / cells;
  const Eigen::Vector3d mid = 0.5 * box_d * kD + Eigen::Vector3d(0.31, -0.17, 0.23) * h;
  if (a.has("header"))
    std::printf("knob,value,outcome,steps_run,time_step_s,max_grain_speed_m_s,max_fluid_speed_m_s,wall_seconds\n");
  // The free runs end after `steps` fluid steps, long before this.
  constexpr double kEndTime = 100;

  // Density ratio: the added-mass lag, at the automatic steps.
  for (double ratio : a.list("ratios", "2.5 1.5 1.1 0.8 0.6 0.5 0.45 0.4 0.3")) {
    dem::System sys = one_sphere(ratio * 1000, mid);
    add_box_walls(sys, box_d * kD);
    CouplingOptions options;
    options.min_density_ratio = 0.01;
    print_row("density_ratio", ratio, stress_run(sys, wet_settings(fluid_box(box_d, cells, nu), options, kEndTime), steps));
  }
  {
    dem::System sys = one_sphere(0.6 * 1000, mid);
    add_box_walls(sys, box_d * kD);
    print_row("density_ratio_guard", 0.6, stress_run(sys, wet_settings(fluid_box(box_d, cells, nu), {}, kEndTime), steps));
  }

  // Fluid CFL: a held sphere in a periodic stream along x.
  const auto stream = [&](double cfl, double courant_limit) {
    cfd::FluidOptions f = fluid_box(box_d, cells, nu);
    f.boundaries[cfd::face_index(0, 0)].type = cfd::BoundaryType::kPeriodic;
    f.boundaries[cfd::face_index(0, 1)].type = cfd::BoundaryType::kPeriodic;
    f.initial_velocity = {0.2, 0, 0};
    f.cfl = cfl;
    f.courant_limit = courant_limit;
    return f;
  };
  const auto held = [&]() {
    dem::System sys = one_sphere(2.5 * 1000, mid);
    sys.grains[0].fixed = true;
    return sys;
  };
  const auto automatic = [](FluidCoupling& c) { return c.stable_time_step(); };
  for (double cfl : a.list("cfl", "0.5 0.8 1 1.3 1.5 1.7")) {
    dem::System sys = held();
    print_row("fluid_cfl", cfl, stress_held(sys, stream(cfl, 1.8), {}, steps, automatic));
  }
  for (const bool limit : {true, false})
    for (double m : a.list("dt-multiples", limit ? "1.5 2 2.2 2.5 3 4 8" : "2.5 4 8")) {
      dem::System sys = held();
      print_row(limit ? "dt_multiple" : "dt_multiple_no_courant_limit", m,
                stress_held(sys, stream(0.8, limit ? 1.8 : 1e9), {}, steps,
                            [m](FluidCoupling& c) { return m * c.stable_time_step(); }));
    }

  // The DEM step: a sphere resting on a DEM floor, the DEM step a multiple of its critical one.
  const auto resting = [&]() {
    dem::System sys = one_sphere(2.5 * 1000, Eigen::Vector3d(mid.x(), mid.y(), 0.5 * kD));
    add_box_walls(sys, box_d * kD);
    return sys;
  };
  double fluid_dt = 0, critical = 0;
  {
    dem::System sys = resting();
    CoupledRun probe(sys, wet_settings(fluid_box(box_d, cells, nu), {}, kEndTime));
    fluid_dt = probe.coupling().stable_time_step();
    critical = probe.dem_critical_step();
  }
  // simulate.time_step = f × the critical step, and the whole such steps within the first
  // automatic fluid step as coupling.dem_substeps.
  const auto dem_step = [&](double f, bool force) {
    coupling::WetRunSettings s = wet_settings(fluid_box(box_d, cells, nu), {}, kEndTime);
    s.time.time_step = f * critical;
    s.dem.force_time_step = force;
    s.coupling.dem_substeps = std::max(1, static_cast<int>(std::floor(fluid_dt / (f * critical))));
    return s;
  };
  for (double f : a.list("dem-factors", "0.25 0.5 1 2 3 4 8")) {
    dem::System sys = resting();
    print_row("dem_step_per_critical", f, stress_run(sys, dem_step(f, true), steps));
  }
  {
    dem::System sys = resting();
    print_row("dem_substeps_refused", 2, stress_run(sys, dem_step(2, false), steps));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_coupling settling|wake|stress ... (see bench/bench_coupling.cpp)\n");
    return 1;
  }
  log::set_tool_name("bench_coupling");
  log::set_level(log::Level::kQuiet);
  std::string cmd = argv[1];
  if (cmd.rfind("--", 0) == 0) cmd = cmd.substr(2);  // --settling, --stress
  const Args a(argc, argv, 2);
  set_thread_count(static_cast<int>(a.integer("threads", 1)));
  try {
    if (cmd == "settling") return cmd_settling(a);
    if (cmd == "stress") return cmd_stress(a);
    if (cmd == "wake") return cmd_wake(a);
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_coupling: %s\n", e.what());
    return static_cast<int>(e.code());
  }
  std::fprintf(stderr, "bench_coupling: unknown command %s (settling, wake or stress)\n", cmd.c_str());
  return 1;
}
