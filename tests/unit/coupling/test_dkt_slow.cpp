// Drafting, kissing and tumbling of two spheres (label slow; issue 7): Glowinski, Pan, Hesla,
// Joseph & Périaux (2001), J. Comput. Phys. 169, 363, as CFDEMcoupling's cfdemSolverIB tutorial
// twoSpheresGlowinskiMPI sets it up (CGS there, SI here): a closed box 1 × 1 × 4 cm (no-slip
// everywhere), two spheres d = 0.167 cm, ρ_p = 1.5 g/cm³, in a fluid ρ_f = 1 g/cm³, ν = 0.01
// cm²/s, g = 981 cm/s², released from rest on the box's axis at z = 3.5 cm (the follower) and
// 3.16 cm (the leader), 2.04 d apart. Re = |w| d/ν reaches ~250.
//
// The reference (tests/data/glowinski_dkt_pos.txt and _vel.txt, A. Hager's digitisation of
// Glowinski's curves for the tutorial's octave/postproc.m). Its
// position curves put the follower at 5.0 cm and the leader at 4.50 cm at t = 0; postproc.m
// shifts both simulated spheres by the one offset 5 − z_follower(0) to overlay them. The curves
// are self-consistent under one common offset (positions = time integrals of the velocities
// within 3 % over the record; at t = 0.249 s, after tumbling, the two curves meet: the pair side
// by side), which makes their initial gap 0.49 cm (2.9 d). But they are not consistent with a
// kiss at contact from that gap: the velocity curves show the kiss sharply (between 0.1585 and
// 0.1625 s the follower drops from −18.1 to −15.8 cm/s and the leader jumps from −12.7 to
// −15.0 cm/s, then the pair moves as a doublet to 0.19 s), and by then the pair has closed only
// 0.245 cm, which from 0.49 cm leaves 1.5 d between centres; the tutorial's 0.34 cm would need
// 0.17 cm. Run here from both gaps with the rigid-body inertia term (IDEM_DKT_INERTIA=rigid,
// below), the tutorial's gap gives the first contact at 0.165 s and the 0.50 cm gap at 0.222 s,
// while both follow the curves alike in the single-sphere phase (t < 0.1 s, within 1–8 %): the
// reference's kiss time fits the tutorial's set-up, and that is what is compared, at 0.160 s,
// with the follower's peak (−18.15 cm/s at 0.152–0.156 s) and the leader's velocity just before
// the kiss (−12.7 cm/s at 0.158 s). IDEM_DKT_LEADER_Z (cm) sets the leader's start.
//
// Symmetry. The tutorial places both spheres exactly on the axis and lets round-off break the
// symmetry; here the scheme is symmetric about the box's mid-planes to the last bit, so the
// follower is moved 0.01 cm (0.06 d, half a cell) along x: nothing in the drafting phase
// changes by more than that relative offset, and the tumbling after the kiss has a seed.
// IDEM_DKT_OFFSET (cm) sets that offset.
//
// Contact. The paper's per-node law, k_n = 2 kN/m per node (its default), on level-set spheres of
// 200 nodes; no global damping (it would damp the fluid-driven motion itself) and friction 0.5
// (the tutorial's). The DEM's automatic step for these 3.7 mg spheres is ~4 µs against fluid
// steps of 0.1–7 ms: up to ~1900 DEM steps per fluid step, which cost microseconds each against
// the fluid's ~0.07 s (0.02 s of DEM in a run), so the DEM is never the limit, and a softer
// spring would only deepen the overlap at the kiss (~1 % of d at the ~2 cm/s closing speed).
//
// Resolution. 8 cells per diameter (the box is 6 d × 6 d × 24 d: 48 × 48 × 192 = 442k cells),
// the cheapest meaningful one (at 4 cells/d the staircase's settling error is +45 %,
// coupled_step.hpp): ~0.07 s per step and 300–700 steps, under a minute on one core;
// IDEM_DKT_CELLS overrides it. Explicit diffusion (as every coupling validation: Crank–Nicolson
// relaxes the imposition); at Re ≈ 200 its diffusion number is ~0.01 once the spheres move, so
// the step is set by the grains' Courant number and the fluid's CFL. IDEM_DKT_DT_FACTOR (at most
// 1: the coupled loop keeps within its stable step) scales the automatic step; IDEM_DKT_END (s)
// ends the run earlier or later; IDEM_DKT_INERTIA picks the load's ρ_f d/dt ∫_p u dV term
// (coupling.internal_inertia): rigid (the default, and what is asserted), fluid or off
// (min_density_ratio 0.4 then: at its bound 1.4 coupled_step.hpp measured it stable with
// threshold ½; with the default 0.15, C_m 0.57 puts the bound at 1.57, and the load check stops
// "off" at step 36). IDEM_DKT_THRESHOLD sets coupling.threshold and IDEM_DKT_SUBTRACT_SHELL=0
// turns coupling.subtract_shell_added_mass off (diagnostics only).
//
// Tolerances, from the method's known accuracy at this resolution. The staircase imposition
// puts the no-slip surface half a cell inside the sphere (rigid_velocity.hpp); at Re ≈ 1 the
// settling velocity comes out 26 % high at 8 cells/d, because there the drag is viscous and
// scales with the drag diameter itself. At Re ≈ 200 the drag is mostly form drag, ∝ C_d d_eff² U²
// with C_d nearly flat in Re, so U ∝ (d³/d_eff²)^½ and the same half-cell shrink (d_eff =
// (1 − 1/8) d) gives U about 14 % high; with the ~3 % of digitising the curves, 15 % on the
// leader's velocity before the kiss and on the follower's peak. The kiss time follows from how
// fast the follower closes a gap of 1 d: both spheres move too fast by about the same fraction,
// so their difference, which sets the time to close, carries at most that fraction too, over
// the drafting phase (from ~0.05 s, when the leader's wake has formed, to the kiss): ±15 % of
// 0.11 s, ±0.016 s. And the peak comes with the kiss: the follower accelerates in the leader's
// wake until the gap, unresolved below a cell (d/8), closes; closing the last two cells (0.25 d)
// at the ≥ 2 cm/s closing speed takes ≤ 0.02 s, so the peak lies within 0.02 s of the contact.
//
// Measured (issue 7, 1 thread, 8 cells/d, the tutorial's gap; reference in brackets):
//   fluid    (Kempe & Fröhlich's face sum, the library's default until this test found it) the
//            internal-inertia term acts as a thrust that grows with the speed (it takes the
//            fluid momentum inside the grain on the coverage at x(t) at both ends of the step,
//            so the faces the staircase gains in front, still at the slower fluid's velocity,
//            and the faces it leaves behind, at the grain's, never cancel between steps): the
//            leader reaches −26.3 cm/s at 0.14 s (−11.9) and accelerates until the fluid under
//            it, 3 d above the floor, stops it at ~0.17 s, before any kiss; the follower peaks at
//            −26.5 cm/s at 0.210 s (−18.15, +46 %); the leader at 0.158 s −24.2 cm/s (−12.7,
//            +91 %); no contact (closest 1.25 d). 690 steps, 53 s. Every comparison fails. A
//            single sphere shows the same (−25.6 cm/s at 0.14 s; −17.5 with a quarter of the
//            step); at Re ≈ 1 the term moves the settling velocity by only 0.5 % (bench_coupling).
//   off      the spheres start too slowly (the added mass one ρ_f V too large): peak −15.4 cm/s
//            at 0.185 s (−15 %), first contact 0.202 s (+0.042 s), the leader before it −14.0
//            cm/s (+10 %). 292 steps, 19 s.
//   rigid    peak −16.0 cm/s at 0.156 s (−12 %), first contact 0.165 s (+0.005 s), the leader
//            before it −14.0 cm/s (+10 %), the peak 0.010 s before the contact: every comparison
//            passes. 335 steps, 23 s. (0.50 cm gap: contact 0.222 s, peak −17.3 cm/s.) Measured
//            with the test's own ρ_f V Δv/Δt added to the load; the library's rigid form now
//            computes the same (and its moment).
//   Those three runs used coupling.threshold ½. With the default 0.15 (coupled_step.hpp: the
//   Stokes drag and a spinning sphere's torque then within 3 %, the added mass 0.70 instead of
//   ½ at 8 cells/d) the spheres start slower, as "off" did, by less: at ρ_s/ρ_f = 1.5 the
//   inertia m + C_m ρ_f V is 10 % larger, and at 0.1 s, before they interact, both are 13 %
//   below the reference. Follower peak −15.5 cm/s at 0.181 s (−14.4 %), first contact 0.191 s
//   (+0.031 s: FAILS the ±0.016 s), leader before it −13.9 cm/s (+9.3 %); 314 steps, 23 s. With
//   0.25: −16.1 cm/s (−11.1 %), contact +0.031 s, leader +2.7 %; with ½: −16.1 (−11.3 %),
//   −0.001 s, −0.8 %. With the held shell's added mass subtracted (the default now; C_m 0.57):
//   follower peak −15.7 cm/s at 0.176 s (−13.7 %), first contact 0.182 s (+0.022 s: still FAILS
//   the ±0.016 s), leader before it −12.8 cm/s (+1.1 %); at 0.1 s both spheres are still 10–12 %
//   below the reference, so the start is slow by more than the added mass. Those figures, and the
//   table below, sub-cycled the DEM at Δt/n within each fluid step; in the coupled loop as it is
//   now (the DEM at its own automatic step, each fluid step whole DEM steps of it) the same run
//   gives peak −15.6 cm/s at 0.176 s (−13.8 %), first contact 0.188 s (+0.028 s: FAILS), leader
//   before it −13.9 cm/s (+10.0 %); 320 steps. At 16 cells/d (before the subtraction): contact
//   +0.0196 s, peak −10.1 %, leader +1.1 %.
//   No run tumbles by 0.25 s: the pair still touches and drifts sideways (0.03–0.14 cm), where
//   the reference has them side by side at 0.249 s.
//   Where the delay comes from (c48e010, the defaults; 2026-12-13). It is not the staircase's
//   resolution, nor the coupling's time step, nor the seed:
//     8 cells/d, step × 1, ½, ¼:              first contact +0.0221, +0.0165, +0.0218 s
//     8 cells/d, no offset, step × 1, ½, ¼:   +0.0182, +0.0233, +0.0245 s
//     16 cells/d (with the subtraction):      +0.0258 s, peak −9.7 %, leader +13.3 % (392 s)
//   so the contact time scatters by ±0.004 s under changes that should not matter (it falls where
//   the two staircases meet), with no trend in Δt or h. The single-sphere phase agrees: at
//   0.02 s both spheres are within 1 % (8) and 7 % (16) of the curves; at 0.1 s the leader is
//   −9.96, −10.21, −10.37 cm/s at 8, 12, 16 cells/d (reference −11.03; the bound below 10.96),
//   converging at about first order to ~−10.8. What differs is the drafting: the follower's
//   excess speed over the leader is 0.8, 3.3, 5.7 cm/s at 0.10, 0.12, 0.14 s in the reference,
//   0.44, 1.17, 2.36 here at 8 cells/d and 0.53, 1.27, 2.20 at 16: the follower gains on the
//   leader at half the reference's rate at both resolutions. (The reference's own kinematics
//   close 0.229 cm by 0.160 s, more than the 0.174 cm that contact from the tutorial's gap
//   needs, reached at ~0.150 s; from the curves' gap they leave 1.57 d at 0.160 s. So its kiss
//   time fits neither gap as a contact, which the comparison above takes at face value.) With
//   threshold ½ at 8 cells/d the follower gains sooner (1.90 d apart at 0.1 s, where the
//   reference and the default have opened to 2.11 and 2.09 d): contact +0.0104 s with the
//   subtraction, −0.0009 s without; at 16 cells/d +0.0136 s (peak −7.1 %, leader +1.6 %), its
//   excess speeds 0.56, 1.36, 2.42 cm/s, as weak as the default's. Those threshold-½ contacts
//   differ because the pair can hover within 1–2 % of d before touching (1.004 d at 0.160 s,
//   contact at 0.170 s; without the subtraction 1.016 d and 0.159 s): the last hundredth of a
//   diameter, a tenth of a cell, is squeezed out at a rate the staircase does not resolve.
//   With the defaults the approach does not hover (1.038 d at 0.180 s, contact at 0.182 s, the
//   velocity exchange there too), so the failure is the drafting, not the contact criterion.
//   The drafting, against the same solver's fixed spheres (bench_coupling wake, 8 cells/d, the
//   defaults; Re 200, the pair 2 d apart, held in a stream started impulsively): the trailing
//   sphere's drag over the leader's is 0.84, 0.53, 0.39, 0.34 after 3, 5, 7, 10 d of flow and
//   0.325 steady (0.23 at 1.5 d). The free follower here, from its acceleration (a = 80 cm/s² at
//   0.12–0.14 s: drag = (ρ_s − ρ_f) V g − (m + C_m ρ_f V) a), has about 0.53 of a lone sphere's drag
//   at its speed, after the leader has fallen 5–6 d: what the fixed pair gives after 5 d. The
//   reference's follower accelerates at ~150 cm/s² there (drag ratio ~0.25), what the fixed pair
//   reaches only once its wake is steady. At 16 cells/d the fixed pair's ratio after 5 d is 0.60
//   (0.53 at 8): the formation does not speed up with resolution. So the delay is how long the
//   leader's wake takes to form (5–10 d of travel here); the steady wake itself is right (the lone sphere's eddy 0.90 d
//   at Re 100 and 1.43 d at Re 200 behind the rear, against about 0.9 and 1.4 in the published
//   steady solutions, Johnson & Patel 1999, not in tests/data; its
//   C_d +8 % and +9 % over Schiller–Naumann at 8 cells/d, +3 % at 16: coupling_wake.csv). What the
//   wake's formation time should be needs a resolved transient reference (none in tests/data).
//   The reference's single-sphere phase, against a bound: a sphere released from rest in an
//   unbounded fluid with Schiller–Naumann drag, C_m = ½ and no history force (an upper bound on
//   its speed, to Schiller–Naumann's ~5 %: the Basset force and the walls both slow it) has 4.43, 8.57, 10.96 cm/s at
//   0.02, 0.05, 0.10 s and 11.54 terminal; the reference leader has 3.71, 8.01, 11.04 (and 12.27
//   at 0.15 s, when the follower's approach pushes it). At 0.1 s the reference sits on the bound,
//   so it lacks the history and wall drag a real sphere has there (several %); this run's leader
//   (9.96) is 9 % under the bound. Part of the 10–12 % deficit is therefore the reference's; how
//   much needs a resolved transient reference (e.g. ten Cate et al. 2002, Phys. Fluids 14, 4012;
//   not in tests/data). The tolerances above are left as derived.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "coupled_scene.hpp"
#include "idem/core/parallel.hpp"
#include "idem/core/timer.hpp"
#include "idem/coupling/coupled_run.hpp"
#include "idem/coupling/coupled_step.hpp"
#include "idem/dem/scene.hpp"

using namespace idem;
using namespace idem::coupling;

namespace {

constexpr double kCm = 1e-2;  // m

double env_or(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v ? std::atof(v) : fallback;
}

// ------------------------------------------------------------------------------ reference

// One digitised curve, sorted by time; linear interpolation between its points.
struct Curve {
  std::vector<double> t, v;
  double at(double time) const {
    if (t.empty()) return NAN;
    if (time <= t.front()) return v.front();
    if (time >= t.back()) return v.back();
    const std::size_t i = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin());
    const double w = (time - t[i - 1]) / (t[i] - t[i - 1]);
    return v[i - 1] + w * (v[i] - v[i - 1]);
  }
};

// A file of rows "t_follow val_follow t_lead val_lead" (the follower's column pair is padded
// with "0 0" where the leader's is longer).
std::pair<Curve, Curve> load_curves(const std::string& name) {
  std::ifstream in(std::string(IDEM_SOURCE_DIR) + "/tests/data/" + name);
  if (!in) ADD_FAILURE() << "reference file tests/data/" << name << " not found";
  std::vector<std::pair<double, double>> follow, lead;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    double tf, vf, tl, vl;
    if (!(row >> tf >> vf >> tl >> vl)) continue;
    if (!(tf == 0 && vf == 0)) follow.emplace_back(tf, vf);
    if (!(tl == 0 && vl == 0)) lead.emplace_back(tl, vl);
  }
  auto curve = [](std::vector<std::pair<double, double>> p) {
    std::stable_sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    Curve c;
    for (const auto& [t, v] : p) {
      c.t.push_back(t);
      c.v.push_back(v);
    }
    return c;
  };
  return {curve(follow), curve(lead)};
}

// ------------------------------------------------------------------------------ the run

struct Sample {
  double t = 0;
  double z_follow = 0, z_lead = 0;  // m
  double w_follow = 0, w_lead = 0;  // m/s, vertical velocity
  double distance = 0;              // m, between the centres
  double x_follow = 0, x_lead = 0;  // m, lateral
};

struct DktRun {
  std::vector<Sample> samples;
  double seconds = 0, seconds_fluid = 0, seconds_dem = 0;
  long steps = 0;
  int max_substeps = 0;
  double min_dt = 1e300, max_dt = 0;
  double diameter = 0;
};

// The load's ρ_f d/dt ∫_p u dV term (coupling.internal_inertia, coupled_step.hpp): rigid (the
// default: Uhlmann's ρ_f V dv/dt), fluid (Kempe & Fröhlich's face sum) or off.
using InertiaTerm = CouplingOptions::InternalInertia;

InertiaTerm inertia_term_from_env() {
  const char* v = std::getenv("IDEM_DKT_INERTIA");
  const std::string s = v ? v : "rigid";
  if (s == "rigid") return InertiaTerm::kRigid;
  if (s == "off") return InertiaTerm::kOff;
  if (s == "fluid") return InertiaTerm::kFluid;
  ADD_FAILURE() << "IDEM_DKT_INERTIA must be rigid, fluid or off, got " << s;
  return InertiaTerm::kRigid;
}

const char* inertia_term_name(InertiaTerm t) {
  return t == InertiaTerm::kRigid ? "rigid" : t == InertiaTerm::kOff ? "off" : "fluid";
}

DktRun run_dkt(double cells_per_diameter, double leader_z, double end_time, InertiaTerm inertia, double dt_factor) {
  idem::test::SphereInBox scene;  // only its fluid settings; the system is built below
  scene.diameter = 0.167 * kCm;
  scene.density_ratio = 1.5;
  scene.fluid_density = 1000;
  scene.viscosity = 0.01 * kCm * kCm;  // 1e-6 m²/s
  scene.cells_per_diameter = cells_per_diameter;
  const Eigen::Vector3d box(1 * kCm, 1 * kCm, 4 * kCm);
  scene.box_diameters = box / scene.diameter;
  cfd::FluidOptions fluid = scene.fluid();
  fluid.viscous_scheme = "explicit";

  dem::System sys;
  sys.shapes.push_back(idem::test::sphere(scene.radius(), 200, scene.level_set_cells_per_radius));
  sys.gravity = scene.gravity;
  sys.material.density = scene.density_ratio * scene.fluid_density;
  sys.material.global_damping = 0;
  sys.material.friction = 0.5;
  dem::Grain g;
  g.shape = 0;
  const double offset = env_or("IDEM_DKT_OFFSET", 0.01) * kCm;  // the follower's lateral seed (header)
  g.position = Eigen::Vector3d(0.5 * kCm + offset, 0.5 * kCm, 3.5 * kCm);  // the follower (upper)
  sys.grains.push_back(g);
  g.position = Eigen::Vector3d(0.5 * kCm, 0.5 * kCm, leader_z);  // the leader
  sys.grains.push_back(g);
  // The box's faces as DEM walls too (the tutorial's wall/gran planes): the fluid's no-slip does
  // not stop a grain that reaches a face.
  sys.walls = dem::box_walls(Eigen::Vector3d::Zero(), box);
  sys.assign_mass_properties();
  for (auto& gr : sys.grains) gr.update_derived();

  CouplingOptions options;
  options.internal_inertia = inertia;
  options.threshold = env_or("IDEM_DKT_THRESHOLD", options.threshold);
  if (const char* v = std::getenv("IDEM_DKT_SUBTRACT_SHELL")) options.subtract_shell_added_mass = std::atoi(v) != 0;
  if (inertia == InertiaTerm::kOff) options.min_density_ratio = 0.4;  // the bound becomes 1.4 (still stable there)
  // The coupled loop (coupled_run.hpp) at the DEM's automatic step; each fluid step is the whole
  // DEM steps within dt_factor × the coupled stable step (at least one), the last one ending on
  // end_time.
  CoupledRun coupled(sys, idem::test::wet_settings(fluid, options, end_time));
  DktRun run;
  run.diameter = scene.diameter;
  Timer timer;
  while (!coupled.done()) {
    const CoupledStepInfo info = coupled.step(dt_factor * coupled.coupling().stable_time_step());
    run.seconds_fluid += info.seconds_coverage + info.seconds_fluid;
    run.seconds_dem += info.seconds_dem;
    run.max_substeps = std::max(run.max_substeps, info.dem_substeps);
    run.min_dt = std::min(run.min_dt, info.dt);
    run.max_dt = std::max(run.max_dt, info.dt);
    Sample s;
    s.t = coupled.time();
    const dem::Grain& f = sys.grains.front();
    const dem::Grain& l = sys.grains.back();
    s.z_follow = f.position.z();
    s.z_lead = l.position.z();
    s.w_follow = f.velocity.z();
    s.w_lead = l.velocity.z();
    s.distance = (f.position - l.position).norm();
    s.x_follow = f.position.x();
    s.x_lead = l.position.x();
    run.samples.push_back(s);
  }
  run.steps = static_cast<long>(run.samples.size());
  run.seconds = timer.seconds();
  return run;
}

// The sample nearest to time t.
const Sample& at(const DktRun& run, double t) {
  const auto it = std::lower_bound(run.samples.begin(), run.samples.end(), t,
                                   [](const Sample& s, double time) { return s.t < time; });
  if (it == run.samples.end()) return run.samples.back();
  if (it != run.samples.begin() && std::fabs(std::prev(it)->t - t) < std::fabs(it->t - t)) return *std::prev(it);
  return *it;
}

}  // namespace

TEST(CoupledDktSlow, TwoSpheresDraftKissAndTumbleAsGlowinski) {
  const auto [pos_follow, pos_lead] = load_curves("glowinski_dkt_pos.txt");
  const auto [vel_follow, vel_lead] = load_curves("glowinski_dkt_vel.txt");
  ASSERT_GT(vel_follow.t.size(), 50u);
  ASSERT_GT(vel_lead.t.size(), 50u);

  // The reference's figures, from the curves themselves.
  double ref_peak = 0, ref_peak_t = 0;
  for (std::size_t i = 0; i < vel_follow.t.size(); ++i)
    if (vel_follow.v[i] < ref_peak) {
      ref_peak = vel_follow.v[i];
      ref_peak_t = vel_follow.t[i];
    }
  const double ref_kiss = 0.160;  // s: the velocity exchange, 0.1585–0.1625 s (file header)
  const double ref_lead_before = vel_lead.at(0.158);
  const double ref_gap0 = (pos_follow.v.front() - pos_lead.v.front());

  const double cells = env_or("IDEM_DKT_CELLS", 8);
  const double leader_z = env_or("IDEM_DKT_LEADER_Z", 3.16) * kCm;
  const double end_time = env_or("IDEM_DKT_END", 0.25);
  const InertiaTerm inertia = inertia_term_from_env();
  const double dt_factor = env_or("IDEM_DKT_DT_FACTOR", 1);
  const DktRun run = run_dkt(cells, leader_z, end_time, inertia, dt_factor);
  ASSERT_FALSE(run.samples.empty());
  const double d = run.diameter;

  // The first contact (centre distance ≤ d, where the DEM spring engages), the closest approach
  // over the run, the follower's peak downward velocity up to the first contact (over the whole
  // run without one), and the leader's velocity just before the first contact.
  std::size_t peak = 0, closest = 0, contact = run.samples.size();
  for (std::size_t i = 0; i < run.samples.size(); ++i) {
    const Sample& s = run.samples[i];
    if (s.distance < run.samples[closest].distance) closest = i;
    if (contact == run.samples.size() && s.distance <= d) contact = i;
  }
  const bool kissed = contact < run.samples.size();
  for (std::size_t i = 0; i < run.samples.size() && i <= contact; ++i)
    if (run.samples[i].w_follow < run.samples[peak].w_follow) peak = i;
  // Without a kiss, the leader at the reference's pre-kiss time.
  const Sample& before = kissed ? run.samples[contact > 0 ? contact - 1 : 0] : at(run, 0.158);
  const double t_kiss = kissed ? run.samples[contact].t : NAN;
  const Sample& last = run.samples.back();
  double max_re = 0;
  for (const Sample& s : run.samples)
    max_re = std::max({max_re, std::fabs(s.w_follow) * d / 1e-6, std::fabs(s.w_lead) * d / 1e-6});

  std::printf("[ figures  ] %.0f cells/d, inertia term %s, step × %g, initial gap %.3f cm (reference curves %.3f cm), "
              "%ld steps of %.2e–%.2e s, ≤ %d DEM sub-steps; %.1f s (fluid %.1f s, DEM %.2f s), %.3f s per step; "
              "max Re %.0f\n",
              cells, inertia_term_name(inertia), dt_factor, (3.5 * kCm - leader_z) / kCm, ref_gap0, run.steps,
              run.min_dt, run.max_dt, run.max_substeps,
              run.seconds, run.seconds_fluid, run.seconds_dem, run.seconds / run.steps, max_re);
  std::printf("[ figures  ] follower peak %.2f cm/s at %.4f s (reference %.2f cm/s at %.4f s; %+.1f %%)\n",
              run.samples[peak].w_follow / kCm, run.samples[peak].t, ref_peak, ref_peak_t,
              100 * (run.samples[peak].w_follow / kCm / ref_peak - 1));
  std::printf("[ figures  ] first contact at %.4f s (reference kiss %.4f s; %+.4f s), closest approach %.4f d at %.4f s\n",
              t_kiss, ref_kiss, t_kiss - ref_kiss, run.samples[closest].distance / d, run.samples[closest].t);
  std::printf("[ figures  ] leader before the kiss %.2f cm/s at %.4f s (reference %.2f cm/s at 0.158 s; %+.1f %%)\n",
              before.w_lead / kCm, before.t, ref_lead_before, 100 * (before.w_lead / kCm / ref_lead_before - 1));
  std::printf("[ figures  ] at %.3f s: follower z %.3f cm x %+.4f cm, leader z %.3f cm x %+.4f cm (%s)\n", last.t,
              last.z_follow / kCm, last.x_follow / kCm - 0.5, last.z_lead / kCm, last.x_lead / kCm - 0.5,
              last.z_follow < last.z_lead ? "tumbled: the follower below" : "not tumbled");
  // Positions as displacements from the start (dz), which needs no offset convention.
  const double z0_follow = 3.5 * kCm;
  for (double t = 0.02; t <= end_time + 1e-9; t += 0.02) {
    const Sample& s = at(run, t);
    std::printf("[ figures  ]   t %.3f s: follower w %7.2f (ref %7.2f) cm/s dz %6.3f (ref %6.3f) cm | leader w %7.2f "
                "(ref %7.2f) cm/s dz %6.3f (ref %6.3f) cm | distance %.3f d\n",
                s.t, s.w_follow / kCm, vel_follow.at(s.t), (s.z_follow - z0_follow) / kCm,
                pos_follow.at(s.t) - pos_follow.at(0), s.w_lead / kCm, vel_lead.at(s.t), (s.z_lead - leader_z) / kCm,
                pos_lead.at(s.t) - pos_lead.at(0), s.distance / d);
  }
  std::fflush(stdout);

  EXPECT_TRUE(kissed) << "the spheres never touched in " << end_time << " s (closest "
                      << run.samples[closest].distance / d << " d)";
  // 15 %: the staircase's settling error at Re ≈ 200 and the digitisation (file header).
  EXPECT_NEAR(run.samples[peak].w_follow / kCm / ref_peak, 1.0, 0.15);
  EXPECT_NEAR(before.w_lead / kCm / ref_lead_before, 1.0, 0.15);
  // ±0.016 s: 15 % of the 0.11 s drafting phase (file header).
  EXPECT_NEAR(t_kiss, ref_kiss, 0.016);
  // The peak comes with the kiss, within the 0.02 s of closing the last two cells (file header).
  EXPECT_NEAR(run.samples[peak].t, t_kiss, 0.02);
}
