// bench_dem_accuracy: the DEM's time against its error (bench/README.md; issue 4,
// Benchmark, "time against error"). Not a test: bench/dem_bench.sh drives it.
//
//   bench_dem_accuracy contact [--vpd "10 15 20 30 40"] [--spacing "5 7.5 10 15 20"]
//                              [--overlap "0.002 0.01 0.05"] [--samples 32] [--header]
//       Two level-set spheres (levelset::make_sphere, R = 0.425 mm, at `vpd` voxels per
//       diameter with nodes d/`spacing` apart), and one sphere on a wall, at overlaps δ/R, in
//       `samples` random orientations and directions, for the paper's per-node law and the
//       traction law. The contact force of ContactModel::evaluate (both grains' nodes, as
//       simulate) is compared with two references (errors: RMS of |F − F_ref| over the samples
//       divided by the RMS of |F_ref|):
//         err_exact_phi     the same nodes with the exact φ = |x − c| − R and normal of the
//                           partner (the test of tests/unit/dem/test_contact.cpp): the error
//                           of the level set's interpolation alone (zero for a wall, whose φ
//                           is exact in idem too);
//         err_exact_shape   per-node law: the nodes moved radially onto the exact sphere, with
//                           the exact φ (the error of the shape's surface as well);
//                           traction law: the continuum answer, F = π R k h² on a plane
//                           and, for two spheres, the same integral over both
//                           caps (∫ k (R − |x − c_b|) n_b dA over a's cap inside b, twice),
//                           evaluated by Simpson's rule (the error of the node quadrature too).
//       "inf" when the reference has no contact node at all while idem has some.
//       Columns: case,law,vpd,spacing_d,nodes,overlap_R,samples,force_N,err_exact_phi,
//                err_exact_shape,abs_err_exact_phi_N,phi_rms_err_m,node_radius_rms_err_m,
//                node_radius_mean_err_m,contact_nodes,eval_ns,forces_ns
//       (spacing_d: the node spacing as d/spacing_d; force_N: RMS |F| of idem; abs_err_exact_phi_N:
//       RMS |F − F_ref| against the first reference, N; phi_rms_err_m: RMS of φ − (|x| − R) over
//       random points of the shell | |x| − R | < 0.05 R; node_radius_rms_err_m, node_radius_mean_err_m:
//       RMS and mean of |node| − R (a negative mean: the level-set sphere is smaller);
//       contact_nodes: mean per evaluation; eval_ns: one ContactModel::evaluate; forces_ns: one
//       Engine::compute_forces of the two-grain system, broad phase included.)
//
//   bench_dem_accuracy levelset [--vpd "10 15 20 30 40"] [--depths "0 0.02 … 0.5"] [--header]
//       φ of the level-set sphere against |x| − R at each depth below the surface (fraction of R):
//         vpd,band_m,depth_R,phi_mean_err_m,phi_rms_err_m,grad_norm_mean,grad_norm_min
//       The per-node force −k φ ∇φ/|∇φ| does the work of ½kφ² only where |∇φ| = 1.
//
//   bench_dem_accuracy column ASSEMBLY [--configs "10:10 15:10 ..."] [--laws "per_node traction"]
//                             [--end-time 0.1] [--spheres] [--analytic] [--noise-runs 3]
//                             [--label M01] [--threads 1] [--header]
//       The collapse of a small column (an assembly from assemble-column, e.g. 6 × 8 grains)
//       with every shape rebuilt at vpd:spacing_d (bench/dem_bench_common.hpp rebuild_shape;
//       --spheres: as levelset::make_sphere of each grain's volume), run for end-time seconds at
//       the automatic time step, for each law. Config `asm` is the assembly's own level sets.
//       The reference of each law is its finest config (largest vpd, then smallest spacing);
//       `finest+1nm#k` (k = 1 … noise-runs) reruns it with grain k−1 moved by ±1 nm along x,
//       which measures how far chaos alone moves the runout: differences from the reference
//       below that spread are not resolved. --analytic adds a per-node run of the assembly's level sets with
//       the analytic sphere contact (for M20). Columns:
//         case,law,config,vpd,spacing_d,nodes_per_grain,time_step_s,steps,wall_s,us_per_step,
//         grain_steps_per_s,node_checks_per_step,front_d,x_disp_d,d_front_d,d_x_disp_d,status
//       front_d: the front beyond the gate, in mean diameters; x_disp_d: mean horizontal
//       displacement / d; d_*: minus the same for the law's reference; status: ok, or the
//       self-check that stopped the run.
#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>

#include "dem_bench_common.hpp"
#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/parallel.hpp"
#include "idem/core/random.hpp"
#include "idem/core/timer.hpp"
#include "idem/dem/engine.hpp"
#include "idem/dem/run.hpp"

namespace fs = std::filesystem;
using namespace idem;
using namespace idem::bench;

namespace {

constexpr double kR = 0.425e-3;  // m, the paper's mean radius

Eigen::Quaterniond random_rotation(Rng& r) {
  const double u1 = r.uniform(), u2 = r.uniform(), u3 = r.uniform();
  return Eigen::Quaterniond(std::sqrt(1 - u1) * std::sin(2 * M_PI * u2), std::sqrt(1 - u1) * std::cos(2 * M_PI * u2),
                            std::sqrt(u1) * std::sin(2 * M_PI * u3), std::sqrt(u1) * std::cos(2 * M_PI * u3))
      .normalized();
}
Eigen::Vector3d random_direction(Rng& r) {
  const double z = r.uniform(-1, 1), a = r.uniform(0, 2 * M_PI), s = std::sqrt(1 - z * z);
  return {s * std::cos(a), s * std::sin(a), z};
}

// The traction law's continuum force between two spheres of radius R at centre distance D
// (N, along the line of centres, repulsive): twice ∫_cap k (R − ρ) (D − R cos θ)/ρ 2π R² sin θ dθ.
double traction_sphere_sphere(double R, double D, double k) {
  const double cmax = D / (2 * R);
  if (cmax >= 1) return 0;
  const double tmax = std::acos(cmax);
  const int n = 20000;
  auto f = [&](double t) {
    const double rho = std::sqrt(R * R + D * D - 2 * R * D * std::cos(t));
    if (rho >= R) return 0.0;
    return k * (R - rho) * (D - R * std::cos(t)) / rho * 2 * M_PI * R * R * std::sin(t);
  };
  double s = f(0) + f(tmax);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * f(tmax * i / n);
  return 2 * s * tmax / n / 3;
}

struct Sums {
  double f2 = 0, e1 = 0, r1 = 0, e2 = 0, r2 = 0, nodes = 0;
  int n = 0;
};

// Node stiffnesses of the law (N/m per node).
double node_k(const dem::Material& m, const dem::Shape& s, int i) {
  return m.law == dem::ContactLaw::kTraction ? m.normal_stiffness_per_area * s.node_area[i] : m.normal_stiffness;
}

// Force on grain a from the nodes of `from` (centre cf, rotation Rf) inside the exact sphere of
// `into` (centre ci), radius R; `project`: nodes moved onto |x − cf| = R first. sign: +1 when the
// nodes are a's, −1 when they are b's (then the force on a is the reaction).
Eigen::Vector3d exact_node_sum(const dem::Material& m, const dem::Shape& s, const Eigen::Vector3d& cf,
                               const Eigen::Matrix3d& Rf, const Eigen::Vector3d& ci, double R, bool project,
                               double sign) {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (int i = 0; i < static_cast<int>(s.nodes.size()); ++i) {
    Eigen::Vector3d x = Rf * s.nodes[i];
    if (project) x *= R / x.norm();
    x += cf;
    const Eigen::Vector3d r = x - ci;
    const double phi = r.norm() - R;
    if (phi < 0) f += sign * (-node_k(m, s, i) * phi * r.normalized());
  }
  return f;
}

int cmd_contact(const Args& a) {
  const auto vpds = a.list("vpd", "10 15 20 30 40");
  const auto spacings = a.list("spacing", "5 7.5 10 15 20");
  const auto overlaps = a.list("overlap", "0.002 0.01 0.05");
  const int samples = static_cast<int>(a.integer("samples", 32));
  const double d = 2 * kR;
  if (a.has("header"))
    std::printf(
        "case,law,vpd,spacing_d,nodes,overlap_R,samples,force_N,err_exact_phi,err_exact_shape,abs_err_exact_phi_N,"
        "phi_rms_err_m,node_radius_rms_err_m,node_radius_mean_err_m,contact_nodes,eval_ns,forces_ns\n");
  for (double vpd : vpds)
    for (double sp : spacings) {
      const levelset::GrainShape g = levelset::make_sphere(kR, vpd, d / sp);
      // The level set's own error: φ against |x| − R in the shell |x| − R ∈ [−0.05R, 0.05R],
      // and the nodes' distance from the exact sphere (RMS, m).
      double phi_err = 0, node_err = 0, node_bias = 0;
      {
        Rng r(hash64(7, static_cast<std::uint64_t>(vpd * 100), static_cast<std::uint64_t>(sp * 100)));
        const int n = 4000;
        for (int k = 0; k < n; ++k) {
          const Eigen::Vector3d x = (kR + r.uniform(-0.05, 0.05) * kR) * random_direction(r);
          phi_err += std::pow(g.phi.value(x) - (x.norm() - kR), 2);
        }
        phi_err = std::sqrt(phi_err / n);
        for (const auto& p : g.nodes.position) {
          node_err += std::pow(p.norm() - kR, 2);
          node_bias += p.norm() - kR;
        }
        node_err = std::sqrt(node_err / g.nodes.position.size());
        node_bias /= g.nodes.position.size();
      }
      for (const std::string law : {"per_node", "traction"}) {
        dem::System sys;
        sys.shapes.push_back(dem::to_dem_shape("ball", g));
        sys.gravity.setZero();
        if (law == "traction") {
          use_traction_law(sys);
        }
        const dem::Material& m = sys.material;
        const dem::Shape& s = sys.shapes[0];
        sys.grains.resize(2);
        sys.walls.push_back(dem::Wall{"floor", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()});
        sys.assign_mass_properties();
        dem::ContactModel model;
        for (double ov : overlaps) {
          for (const std::string kase : {"sphere_sphere", "sphere_wall"}) {
            const bool wall = kase == "sphere_wall";
            Rng rng(hash64(static_cast<std::uint64_t>(vpd * 100), static_cast<std::uint64_t>(sp * 100),
                           static_cast<std::uint64_t>(ov * 1e6)));
            Sums S;
            double eval_s = 0, forces_s = 0;
            long evals = 0, forces_calls = 0;
            for (int k = 0; k < samples; ++k) {
              dem::Grain& A = sys.grains[0];
              dem::Grain& B = sys.grains[1];
              A.orientation = random_rotation(rng);
              B.orientation = random_rotation(rng);
              const Eigen::Vector3d u = wall ? Eigen::Vector3d(0, 0, -1) : random_direction(rng);
              const double D = 2 * kR - ov * kR;
              A.position = wall ? Eigen::Vector3d(0, 0, kR - ov * kR) : Eigen::Vector3d::Zero();
              // B far away in the wall case (it must not touch A or the wall).
              B.position = wall ? Eigen::Vector3d(0, 0, 100 * kR) : Eigen::Vector3d(D * u);
              A.update_derived();
              B.update_derived();
              const dem::Pair pair{0, wall ? -1 : 1};
              const dem::PairResult r = model.evaluate(sys, pair, 1e-7, nullptr);
              const Eigen::Vector3d F = r.force_a;
              Eigen::Vector3d F1, F2;
              if (wall) {
                F1 = F2 = Eigen::Vector3d::Zero();
                for (int i = 0; i < static_cast<int>(s.nodes.size()); ++i) {
                  const Eigen::Vector3d x = A.rotation * s.nodes[i];
                  const double phi1 = A.position.z() + x.z();
                  const double phi2 = A.position.z() + kR * x.normalized().z();
                  if (phi1 < 0) F1.z() += -node_k(m, s, i) * phi1;
                  if (phi2 < 0) F2.z() += -node_k(m, s, i) * phi2;
                }
                if (law == "traction") F2 = Eigen::Vector3d(0, 0, M_PI * kR * m.normal_stiffness_per_area * std::pow(ov * kR, 2));
              } else {
                F1 = exact_node_sum(m, s, A.position, A.rotation, B.position, kR, false, 1) +
                     exact_node_sum(m, s, B.position, B.rotation, A.position, kR, false, -1);
                if (law == "traction") {
                  F2 = -u * traction_sphere_sphere(kR, D, m.normal_stiffness_per_area);
                } else {
                  F2 = exact_node_sum(m, s, A.position, A.rotation, B.position, kR, true, 1) +
                       exact_node_sum(m, s, B.position, B.rotation, A.position, kR, true, -1);
                }
              }
              S.f2 += F.squaredNorm();
              S.e1 += (F - F1).squaredNorm();
              S.r1 += F1.squaredNorm();
              S.e2 += (F - F2).squaredNorm();
              S.r2 += F2.squaredNorm();
              S.nodes += r.contact_nodes;
              ++S.n;
              // Timing: repeat the evaluation, then the two-grain compute_forces.
              Timer t;
              int reps = 0;
              do {
                for (int q = 0; q < 50; ++q) {
                  const dem::PairResult rr = model.evaluate(sys, pair, 1e-7, nullptr);
                  if (rr.contact_nodes < 0) std::abort();
                }
                reps += 50;
              } while (t.seconds() < 0.002);
              eval_s += t.seconds();
              evals += reps;
              dem::System one = sys;
              if (wall) {
                one.grains.resize(1);
              } else {
                one.walls.clear();
              }
              dem::Engine e(one);
              Timer t2;
              int reps2 = 0;
              do {
                for (int q = 0; q < 20; ++q) e.compute_forces(1e-7);
                reps2 += 20;
              } while (t2.seconds() < 0.002);
              forces_s += t2.seconds();
              forces_calls += reps2;
            }
            const double e1 = S.r1 > 0 ? std::sqrt(S.e1 / S.r1) : (S.e1 > 0 ? INFINITY : 0.0);
            const double e2 = S.r2 > 0 ? std::sqrt(S.e2 / S.r2) : (S.e2 > 0 ? INFINITY : 0.0);
            std::printf("%s,%s,%g,%g,%zu,%g,%d,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s\n", kase.c_str(), law.c_str(), vpd, sp,
                        s.nodes.size(), ov, S.n, num(std::sqrt(S.f2 / S.n)).c_str(),
                        std::isinf(e1) ? "inf" : num(e1, 4).c_str(), std::isinf(e2) ? "inf" : num(e2, 4).c_str(),
                        num(std::sqrt(S.e1 / S.n), 4).c_str(), num(phi_err, 4).c_str(), num(node_err, 4).c_str(), num(node_bias, 4).c_str(),
                        num(S.nodes / S.n, 4).c_str(), num(1e9 * eval_s / evals, 4).c_str(),
                        num(1e9 * forces_s / forces_calls, 4).c_str());
            std::fflush(stdout);
          }
        }
      }
    }
  return 0;
}

// φ of a level-set sphere against the exact |x| − R with depth: mean error and mean |∇φ| of the
// trilinear interpolant over random points at each depth (the per-node force is −k φ ∇φ/|∇φ|,
// the work of which equals the drop of ½kφ² only where |∇φ| = 1).
int cmd_levelset(const Args& a) {
  if (a.has("assembly")) {
    // |∇φ| at the nodes of every shape of an assembly, and one grid spacing inside them.
    dem::System sys = load_system(a.str("assembly"));
    double g0 = 0, g1 = 0;
    long n = 0;
    for (const auto& s : sys.shapes)
      for (const auto& p : s.nodes) {
        Eigen::Vector3d grad, grad1;
        s.phi.value_and_gradient(p, grad);
        s.phi.value_and_gradient(p - s.phi.spacing() * grad.normalized(), grad1);
        g0 += grad.norm();
        g1 += grad1.norm();
        ++n;
      }
    std::printf("assembly,%s,grad_norm_at_nodes,%s,grad_norm_one_spacing_inside,%s\n", a.str("assembly").c_str(),
                num(g0 / n, 4).c_str(), num(g1 / n, 4).c_str());
    return 0;
  }
  if (a.has("header")) std::printf("vpd,band_m,depth_R,phi_mean_err_m,phi_rms_err_m,grad_norm_mean,grad_norm_min\n");
  for (double vpd : a.list("vpd", "10 15 20 30 40")) {
    const levelset::GrainShape g = levelset::make_sphere(kR, vpd, 0.1 * 2 * kR);
    for (double depth : a.list("depths", "0 0.02 0.05 0.1 0.2 0.3 0.5")) {
      Rng r(hash64(11, static_cast<std::uint64_t>(vpd * 100), static_cast<std::uint64_t>(depth * 1000)));
      double e = 0, e2 = 0, gsum = 0, gmin = 1e300;
      const int n = 2000;
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d x = (kR - depth * kR) * random_direction(r);
        Eigen::Vector3d grad;
        const double phi = g.phi.value_and_gradient(x, grad);
        e += phi - (x.norm() - kR);
        e2 += std::pow(phi - (x.norm() - kR), 2);
        gsum += grad.norm();
        gmin = std::min(gmin, grad.norm());
      }
      std::printf("%g,%s,%g,%s,%s,%s,%s\n", vpd, num(g.phi.band()).c_str(), depth, num(e / n, 4).c_str(),
                  num(std::sqrt(e2 / n), 4).c_str(), num(gsum / n, 4).c_str(), num(gmin, 4).c_str());
    }
  }
  return 0;
}

struct ColumnRow {
  std::string kase, law, config;
  double vpd = 0, spacing = 0, nodes = 0, dt = 0, wall = 0, node_checks = 0;
  long steps = 0;
  Runout out;
  std::string status = "ok";
  bool ref_candidate = false;
};

ColumnRow run_column(const io::Assembly& asmb, const std::string& kase, const std::string& law, const std::string& config,
                     double vpd, double sp, bool spheres, bool analytic, double end_time, int perturbed = 0,
                     double perturb = 0) {
  ColumnRow row;
  row.kase = kase;
  row.law = law;
  row.config = config;
  row.vpd = vpd;
  row.spacing = sp;
  dem::System sys = vpd > 0 ? rebuild_system(asmb, vpd, 1.0 / sp, spheres)
                            : dem::system_from_assembly(asmb, Eigen::Vector3d(0, 0, -9.81));
  if (law == "traction") use_traction_law(sys);
  if (perturb != 0) sys.grains[perturbed % sys.grains.size()].position.x() += perturb;
  row.nodes = mean_nodes_per_grain(sys);
  const std::vector<Eigen::Vector3d> start = positions(sys);
  const double xg = gate_x(sys);
  dem::TimeSettings t;
  t.end_time = end_time;
  t.output_interval = end_time;
  dem::DemSettings s;
  s.analytic_spheres = analytic;
  s.observable_interval = 1000;
  try {
    dem::Runner r(sys, t, s);
    row.dt = r.time_step();
    const dem::RunSummary sum = r.run("", "");
    row.steps = sum.steps;
    row.wall = sum.wall_seconds;
    row.node_checks = double(sum.node_checks) / std::max<std::int64_t>(sum.steps, 1);
    row.out = runout(sys, start, xg);
  } catch (const Error& e) {
    row.status = field(e.what());
    row.out.front = row.out.x_disp = NAN;
  }
  std::fprintf(stderr, "bench_dem_accuracy column %s %s %s: %ld steps in %.1f s, front %.3f d (%s)\n", kase.c_str(),
               law.c_str(), config.c_str(), row.steps, row.wall, row.out.front, row.status.substr(0, 60).c_str());
  return row;
}

int cmd_column(const Args& a) {
  const std::string path = a.at(0, "ASSEMBLY");
  const io::Assembly asmb = io::read_assembly(path);
  const std::string kase = a.str("label", fs::path(path).stem().string());
  const bool spheres = a.has("spheres");
  const double end_time = a.num("end-time", 0.1);
  const long noise_runs = a.integer("noise-runs", 3);
  set_thread_count(static_cast<int>(a.integer("threads", 1)));
  std::vector<std::pair<double, double>> configs;
  {
    std::string s = a.str("configs", "10:10 15:10 20:10 30:10 40:10 20:5 20:7.5 20:15 20:20 40:20");
    std::replace(s.begin(), s.end(), ',', ' ');
    std::istringstream in(s);
    std::string c;
    while (in >> c) {
      const auto colon = c.find(':');
      configs.emplace_back(std::atof(c.substr(0, colon).c_str()), std::atof(c.substr(colon + 1).c_str()));
    }
  }
  std::vector<std::string> laws;
  {
    std::istringstream in(a.str("laws", "per_node traction"));
    std::string l;
    while (in >> l) laws.push_back(l);
  }
  std::vector<ColumnRow> rows;
  for (const auto& law : laws) {
    const size_t first = rows.size();
    rows.push_back(run_column(asmb, kase, law, "asm", 0, 0, spheres, false, end_time));
    size_t best = first;
    double bv = -1, bs = 1e300;
    for (const auto& [vpd, sp] : configs) {
      rows.push_back(run_column(asmb, kase, law, cat(vpd, ":", sp), vpd, sp, spheres, false, end_time));
      if (vpd > bv || (vpd == bv && sp > 0 && 1.0 / sp < bs)) {
        bv = vpd;
        bs = 1.0 / sp;
        best = rows.size() - 1;
      }
    }
    const ColumnRow finest = rows[best];
    for (long k = 1; k <= noise_runs; ++k)
      rows.push_back(run_column(asmb, kase, law, cat(finest.config, "+1nm#", k), finest.vpd, finest.spacing, spheres, false,
                                end_time, static_cast<int>(k - 1), k % 2 ? 1e-9 : -1e-9));
    if (a.has("analytic") && law == "per_node")
      rows.push_back(run_column(asmb, kase, law, "asm_analytic", 0, 0, spheres, true, end_time));
    const ColumnRow ref = rows[best];
    if (a.has("header") && first == 0)
      std::printf(
          "case,law,config,vpd,spacing_d,nodes_per_grain,time_step_s,steps,wall_s,us_per_step,grain_steps_per_s,"
          "node_checks_per_step,front_d,x_disp_d,d_front_d,d_x_disp_d,status\n");
    for (size_t k = first; k < rows.size(); ++k) {
      const ColumnRow& r = rows[k];
      const double n = static_cast<double>(asmb.grain_shape.size());
      std::printf("%s,%s,%s,%s,%s,%s,%s,%ld,%s,%s,%s,%s,%s,%s,%s,%s,%s\n", r.kase.c_str(), r.law.c_str(), r.config.c_str(),
                  r.vpd > 0 ? num(r.vpd).c_str() : "", r.spacing > 0 ? num(r.spacing).c_str() : "", num(r.nodes).c_str(),
                  num(r.dt, 6).c_str(), r.steps, num(r.wall, 4).c_str(), num(1e6 * r.wall / std::max(r.steps, 1L), 4).c_str(),
                  num(n * r.steps / r.wall, 4).c_str(), num(r.node_checks, 5).c_str(), num(r.out.front, 5).c_str(),
                  num(r.out.x_disp, 5).c_str(), num(r.out.front - ref.out.front, 4).c_str(),
                  num(r.out.x_disp - ref.out.x_disp, 4).c_str(), r.status.c_str());
    }
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_dem_accuracy contact|column ... (see bench/bench_dem_accuracy.cpp)\n");
    return 1;
  }
  log::set_tool_name("bench_dem_accuracy");
  log::set_level(log::Level::kQuiet);
  const std::string cmd = argv[1];
  const Args a(argc, argv, 2);
  try {
    if (cmd == "contact") return cmd_contact(a);
    if (cmd == "levelset") return cmd_levelset(a);
    if (cmd == "column") return cmd_column(a);
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_dem_accuracy: %s\n", e.what());
    return static_cast<int>(e.code());
  }
  std::fprintf(stderr, "bench_dem_accuracy: unknown command %s\n", cmd.c_str());
  return 1;
}
