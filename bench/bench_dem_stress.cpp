// bench_dem_stress: the DEM pushed to and past its limits (bench/README.md: time steps up
// to and past the stable limit, deep initial overlaps, fast impacts; issue 4, Benchmark,
// "stability stress"). Every run goes through simulate's run loop (dem::Runner) with its
// self-checks; a run they stop is recorded with the check that fired (the NumericalError's
// message names it), never hidden. Not a test: bench/dem_bench.sh drives it.
//
// Energy bookkeeping (all subcommands): the run loop is leapfrog (kick, then drift), so
// velocities live at half steps; the mechanical energy at step n is
//   E_n = ½(K_{n−½} + K_{n+½}) + U_n − W_gravity(x_n),
// with U_n the contacts' elastic energy (½k d² + ½|F_s|²/k_s over the contact nodes) at x_n. The
// global damping's dissipation is summed from its centred form (dem/engine.hpp): per step
// γ Δt Σ (m |v̄|² + L̄·ω̄), v̄ = (v_{n−½} + v_{n+½})/2. Friction's dissipation is not counted, so
// a balance E + D_damping − E_0 can only fall (friction) or stay; a rise is energy made by the
// integrator.
//
//   bench_dem_stress timestep [--factors "0.25 0.5 1 2 4 8 16"] [--column SMALL.h5]
//                             [--column-end 0.1] [--header]
//       The automatic time step times each factor (forced past the limit: force_time_step),
//       on (a) a head-on collision of two level-set spheres (R = 0.425 mm, 20 voxels per d, nodes
//       d/10 apart) at ±0.05 m/s, no gravity, damping or friction, both laws; (b) the small column
//       (with its damping and friction), per-node law. Columns:
//         case,law,factor,time_step_s,critical_s,steps,wall_s,energy_drift,energy_max_dev,
//         momentum_err,max_overlap_m,x_disp_d,d_x_disp_d,status
//       energy_drift: (E_end + D_damping − E_0)/E_scale at the end; energy_max_dev: the largest
//       |E + D − E_0|/E_scale over the run (for the collision this includes the O(Δt²)
//       oscillation of leapfrog's energy during contact); E_scale: the collision's kinetic
//       energy, or the column's drop in potential energy at the end; momentum_err: |ΔP|/|P_1|
//       (P_1 the momentum of one sphere; collision only); x_disp_d: mean horizontal displacement /
//       d (column), d_x_disp_d: minus that at the smallest factor.
//   bench_dem_stress overlap [--fractions "0.05 0.2 0.5"] [--factors "1 0.1"] [--header]
//       Two level-set spheres at rest placed overlapping by f·R, no gravity, damping or friction,
//       run for 1 ms at each factor × the automatic time step, both laws. Columns:
//         case,law,overlap_R,dt_factor,overlap_m,band_m,elastic_energy_J,separation_speed_m_s,
//         final_gap_m,max_overlap_m,steps,status,relaxed_energy_drift,relaxed_energy_max_dev,
//         relaxed_separation_speed_m_s
//       elastic_energy_J: the contacts' energy at t = 0 (what the separation turns into speed);
//       relaxed_*: the same run with the energy check's tolerance raised to 1e9 (the other checks
//       stay), with the energy balance of the file header relative to elastic_energy_J: it tells
//       whether a run the energy check stopped really gained energy.
//       The automatic step assumes 4 contact nodes per side; a deep overlap engages many more,
//       so the factor 0.1 shows whether the overlap itself is resolvable with a fitting step.
//   bench_dem_stress impact [--speeds "0.1 1 10 50 100 200"] [--header]
//       One level-set sphere falling on a wall (no gravity, damping or friction) at each speed,
//       from 1 % of R above it, at the automatic time step, both laws. Columns:
//         case,law,speed_m_s,time_step_s,max_overlap_m,limit_m,overlap_per_limit,restitution,
//         energy_ratio,steps,status
//       limit_m: the overlap beyond which the self-check stops a wall contact (0.25 d);
//       restitution: rebound speed / impact speed; energy_ratio: kinetic energy after / before.
#include <Eigen/Geometry>
#include <cstdio>
#include <functional>

#include "dem_bench_common.hpp"
#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/parallel.hpp"
#include "idem/core/timer.hpp"
#include "idem/dem/engine.hpp"
#include "idem/dem/run.hpp"

using namespace idem;
using namespace idem::bench;

namespace {

constexpr double kR = 0.425e-3;  // m

// Which self-check stopped a run, from its message.
std::string check_of(const std::string& what) {
  if (what.find("non-finite") != std::string::npos) return "nan_check";
  if (what.find("band") != std::string::npos) return "overlap_check";
  if (what.find("energy grew") != std::string::npos) return "energy_check";
  return "error";
}

dem::System two_spheres(const std::string& law) {
  dem::System sys;
  sys.shapes.push_back(dem::to_dem_shape("ball", levelset::make_sphere(kR, 20, 0.1 * 2 * kR)));
  sys.gravity.setZero();
  sys.material.global_damping = 0;
  sys.material.friction = 0;
  if (law == "traction") use_traction_law(sys);
  sys.grains.resize(2);
  return sys;
}

// Energy bookkeeping over a run (see the file header), fed before each step.
struct EnergyTrack {
  double e0 = NAN, scale = 1, max_dev = 0, last = 0, damping = 0;
  double k_prev = 0, pe_prev = 0;
  std::vector<Eigen::Vector3d> v_prev, l_prev, w_prev, x0;
  bool started = false;
  double kinetic(const dem::System& s) const {
    double k = 0;
    for (const auto& g : s.grains) k += g.kinetic_energy();
    return k;
  }
  double potential(const dem::System& s) const {
    double p = 0;
    for (size_t i = 0; i < s.grains.size(); ++i) p -= s.grains[i].mass * s.gravity.dot(s.grains[i].position - x0[i]);
    return p;
  }
  void start(const dem::System& s) {
    x0 = positions(s);
    k_prev = kinetic(s);
    pe_prev = 0;
    for (const auto& g : s.grains) {
      v_prev.push_back(g.velocity);
      l_prev.push_back(g.rotation * g.body_momentum);
      w_prev.push_back(g.angular_velocity);
    }
    started = true;
  }
  // Called before step n+1: velocities are v_{n+½}, positions x_{n+1}; the engine's stats hold
  // U_n of the forces at x_n.
  void sample(const dem::System& s, const dem::Engine& e) {
    const double k_now = kinetic(s);
    const double gamma = s.material.global_damping;
    if (e.step_count > 0) {
      const double dt = e.time / e.step_count;
      for (size_t i = 0; i < s.grains.size(); ++i) {
        const auto& g = s.grains[i];
        const Eigen::Vector3d vb = 0.5 * (v_prev[i] + g.velocity);
        const Eigen::Vector3d lb = 0.5 * (l_prev[i] + g.rotation * g.body_momentum);
        const Eigen::Vector3d wb = 0.5 * (w_prev[i] + g.angular_velocity);
        damping += gamma * dt * (g.mass * vb.squaredNorm() + lb.dot(wb));
      }
      const double en = 0.5 * (k_prev + k_now) + e.stats().elastic_energy + pe_prev;
      if (std::isnan(e0)) e0 = en;
      last = en + damping - e0;
      max_dev = std::max(max_dev, std::fabs(last));
    }
    k_prev = k_now;
    pe_prev = potential(s);
    for (size_t i = 0; i < s.grains.size(); ++i) {
      v_prev[i] = s.grains[i].velocity;
      l_prev[i] = s.grains[i].rotation * s.grains[i].body_momentum;
      w_prev[i] = s.grains[i].angular_velocity;
    }
  }
};

struct Outcome {
  std::string status = "ok";
  dem::RunSummary sum;
  double dt = 0, critical = 0;
};

// Runs `sys` with the Runner (its self-checks), feeding `track` before every step.
// `energy_tolerance` > 0 replaces the energy check's tolerance (a diagnostic run).
Outcome run(dem::System& sys, double end_time, std::optional<double> dt_factor, EnergyTrack* track,
            double energy_tolerance = 0) {
  Outcome o;
  dem::TimeSettings t;
  t.end_time = end_time;
  t.output_interval = end_time;
  dem::DemSettings s;
  s.observable_interval = 100000;
  if (energy_tolerance > 0) s.energy_growth_tolerance = energy_tolerance;
  if (dt_factor) {
    dem::Runner probe(sys, t, s);
    t.time_step = *dt_factor * probe.time_step();
    s.force_time_step = true;
  }
  try {
    dem::Runner r(sys, t, s);
    o.dt = r.time_step();
    o.critical = r.critical_step();
    if (track) track->start(sys);
    r.start();  // Runner::run's loop, step by step, to sample before every step
    while (!r.done()) {
      if (track) track->sample(sys, r.engine());
      r.advance();
    }
    o.sum = r.finish();
  } catch (const NumericalError& e) {
    o.status = check_of(e.what()) + ": " + field(e.what());
  }
  return o;
}

int cmd_timestep(const Args& a) {
  const auto factors = a.list("factors", "0.25 0.5 1 2 4 8 16");
  if (a.has("header"))
    std::printf(
        "case,law,factor,time_step_s,critical_s,steps,wall_s,energy_drift,energy_max_dev,momentum_err,max_overlap_m,"
        "x_disp_d,d_x_disp_d,status\n");
  // (a) head-on collision.
  for (const std::string law : {"per_node", "traction"})
    for (double f : factors) {
      dem::System sys = two_spheres(law);
      const double v = 0.05, gap = 0.01 * kR;
      sys.grains[0].position = Eigen::Vector3d(-kR - 0.5 * gap, 0, 0);
      sys.grains[1].position = Eigen::Vector3d(kR + 0.5 * gap, 0, 0);
      sys.grains[1].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
      sys.assign_mass_properties();
      sys.grains[0].velocity = Eigen::Vector3d(v, 0, 0);
      sys.grains[1].velocity = Eigen::Vector3d(-v, 0, 0);
      EnergyTrack tr;
      const Outcome o = run(sys, 1e-3, f, &tr);
      const double k0 = sys.grains[0].mass * v * v;  // both spheres
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (const auto& g : sys.grains) p += g.mass * g.velocity;
      const double perr = p.norm() / (sys.grains[0].mass * v);
      std::printf("head_on,%s,%g,%s,%s,%lld,%s,%s,%s,%s,%s,,,%s\n", law.c_str(), f, num(o.dt).c_str(), num(o.critical).c_str(),
                  static_cast<long long>(o.sum.steps), num(o.sum.wall_seconds, 4).c_str(), num(tr.last / k0, 4).c_str(),
                  num(tr.max_dev / k0, 4).c_str(), num(perr, 3).c_str(), num(o.sum.max_overlap, 4).c_str(),
                  o.status.c_str());
      std::fflush(stdout);
    }
  // (b) the small column.
  if (a.has("column")) {
    const io::Assembly asmb = io::read_assembly(a.str("column"));
    const double end = a.num("column-end", 0.1);
    double ref = NAN;
    for (double f : factors) {
      dem::System sys = dem::system_from_assembly(asmb, Eigen::Vector3d(0, 0, -9.81));
      const auto start = positions(sys);
      EnergyTrack tr;
      const Outcome o = run(sys, end, f, &tr);
      double drop = 0;
      for (size_t i = 0; i < sys.grains.size(); ++i)
        drop += sys.grains[i].mass * sys.gravity.dot(sys.grains[i].position - start[i]);
      const double scale = std::max(std::fabs(drop), 1e-300);
      const double xd = o.status == "ok" ? runout(sys, start, gate_x(sys)).x_disp : NAN;
      if (std::isnan(ref) && o.status == "ok") ref = xd;
      std::printf("column,per_node,%g,%s,%s,%lld,%s,%s,%s,,%s,%s,%s,%s\n", f, num(o.dt).c_str(), num(o.critical).c_str(),
                  static_cast<long long>(o.sum.steps), num(o.sum.wall_seconds, 4).c_str(), num(tr.last / scale, 4).c_str(),
                  num(tr.max_dev / scale, 4).c_str(), num(o.sum.max_overlap, 4).c_str(), num(xd, 5).c_str(),
                  num(xd - ref, 4).c_str(), o.status.c_str());
      std::fprintf(stderr, "bench_dem_stress column factor %g: %s\n", f, o.status.substr(0, 80).c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}

int cmd_overlap(const Args& a) {
  if (a.has("header"))
    std::printf(
        "case,law,overlap_R,dt_factor,overlap_m,band_m,elastic_energy_J,separation_speed_m_s,final_gap_m,max_overlap_m,"
        "steps,status,relaxed_energy_drift,relaxed_energy_max_dev,relaxed_separation_speed_m_s\n");
  for (const std::string law : {"per_node", "traction"})
    for (double f : a.list("fractions", "0.05 0.2 0.5"))
      for (double factor : a.list("factors", "1 0.1")) {
      dem::System sys = two_spheres(law);
      sys.grains[0].position = Eigen::Vector3d(-kR + 0.5 * f * kR, 0, 0);
      sys.grains[1].position = Eigen::Vector3d(kR - 0.5 * f * kR, 0, 0);
      sys.grains[1].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
      sys.assign_mass_properties();
      double u0;
      {
        dem::System copy = sys;
        dem::Engine e(copy);
        e.compute_forces(1e-7);
        u0 = e.stats().elastic_energy;
      }
      dem::System diag = sys;
      const Outcome o = run(sys, 1e-3, factor, nullptr);
      const double vsep = (sys.grains[1].velocity - sys.grains[0].velocity).x();
      const double gap = (sys.grains[1].position - sys.grains[0].position).norm() - 2 * kR;
      // The same run with the energy check relaxed, and the energy balance of the file header.
      EnergyTrack tr;
      const Outcome od = run(diag, 1e-3, factor, &tr, 1e9);
      const double u_ref = std::max(u0, 1e-300);
      std::printf("two_spheres,%s,%g,%g,%s,%s,%s,%s,%s,%s,%lld,%s,%s,%s,%s\n", law.c_str(), f, factor, num(f * kR).c_str(),
                  num(sys.shapes[0].phi.band()).c_str(), num(u0, 4).c_str(),
                  o.status == "ok" ? num(vsep, 4).c_str() : "", o.status == "ok" ? num(gap, 4).c_str() : "",
                  num(o.sum.max_overlap, 4).c_str(), static_cast<long long>(o.sum.steps), o.status.c_str(),
                  od.status == "ok" ? num(tr.last / u_ref, 4).c_str() : "",
                  od.status == "ok" ? num(tr.max_dev / u_ref, 4).c_str() : "",
                  od.status == "ok" ? num((diag.grains[1].velocity - diag.grains[0].velocity).x(), 4).c_str()
                                    : check_of(od.status).c_str());
      std::fflush(stdout);
    }
  return 0;
}

int cmd_impact(const Args& a) {
  if (a.has("header"))
    std::printf(
        "case,law,speed_m_s,time_step_s,max_overlap_m,limit_m,overlap_per_limit,restitution,energy_ratio,steps,"
        "status\n");
  for (const std::string law : {"per_node", "traction"})
    for (double v : a.list("speeds", "0.1 1 10 50 100 200")) {
      dem::System sys = two_spheres(law);
      sys.grains.resize(1);
      sys.walls.push_back(dem::Wall{"floor", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()});
      sys.grains[0].position = Eigen::Vector3d(0, 0, 1.01 * kR);
      sys.grains[0].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
      sys.assign_mass_properties();
      sys.grains[0].velocity = Eigen::Vector3d(0, 0, -v);
      const double m = sys.grains[0].mass;
      // Approach, then a generous contact time: the per-node contact of n nodes lasts about
      // π sqrt(m / (n k_n)), < 0.1 ms here; 1 ms leaves it room.
      const Outcome o = run(sys, 0.01 * kR / v + 1e-3, std::nullopt, nullptr);
      const double limit = 0.25 * sys.shapes[0].equivalent_diameter;
      const double vz = sys.grains[0].velocity.z();
      const bool ok = o.status == "ok";
      std::printf("sphere_wall,%s,%g,%s,%s,%s,%s,%s,%s,%lld,%s\n", law.c_str(), v, num(o.dt).c_str(),
                  num(o.sum.max_overlap, 4).c_str(), num(limit, 4).c_str(), num(o.sum.max_overlap / limit, 4).c_str(),
                  ok ? num(vz / v, 4).c_str() : "", ok ? num(sys.grains[0].kinetic_energy() / (0.5 * m * v * v), 4).c_str() : "",
                  static_cast<long long>(o.sum.steps), o.status.c_str());
      std::fflush(stdout);
    }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_dem_stress timestep|overlap|impact ... (see bench/bench_dem_stress.cpp)\n");
    return 1;
  }
  log::set_tool_name("bench_dem_stress");
  log::set_level(log::Level::kQuiet);
  set_thread_count(1);
  const std::string cmd = argv[1];
  const Args a(argc, argv, 2);
  try {
    if (cmd == "timestep") return cmd_timestep(a);
    if (cmd == "overlap") return cmd_overlap(a);
    if (cmd == "impact") return cmd_impact(a);
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_dem_stress: %s\n", e.what());
    return static_cast<int>(e.code());
  }
  std::fprintf(stderr, "bench_dem_stress: unknown command %s\n", cmd.c_str());
  return 1;
}
