// bench_cfd: the lid-driven cavity as a benchmark (bench/README.md: time against error,
// measured on the same run). Not a test: bench/cavity_vs_icofoam.sh drives it, beside OpenFOAM's
// icoFoam on the same grids, and writes the CSV files.
//
//   bench_cfd cavity --re R --n N [--threads T] [--steady TOL] [--t-end T] [--steps S]
//                    [--planner estimate|measure] [--cfl C] [--diffusion-number D]
//       runs idem's fluid on the unit cavity (lid 1 m/s, ν = 1/R, N² cells, one periodic cell
//       in y) from rest until max|∂u/∂t| < TOL m/s² (default 1e-5), or to T s, or for S steps,
//       and prints one CSV row:
//         solver,re,n,threads,steps,sim_time_s,wall_s,cell_updates_per_s,u_error,v_error,max_div_rel
//       wall_s is the time loop alone (the solver's set-up and FFTW planning are excluded,
//       as icoFoam's blockMesh is); u_error, v_error: max |centreline − Ghia et al. 1982| (m/s)
//       over Ghia's points; max_div_rel: max|∇·u|·h/U at the end.
//       --save PREFIX also writes the centrelines to PREFIX_u.txt (z u) and PREFIX_v.txt (x w).
//   bench_cfd ghia --re R --u FILE --v FILE
//       prints u_error,v_error for centrelines given as "position value" lines (icoFoam's).
//   bench_cfd reference --re R --fine PREFIX --coarse PREFIX --out PREFIX
//       Richardson-extrapolates two saved idem centrelines on grids h and 2h of the second-order
//       scheme, (4 f_h − f_2h)/3, at Ghia's points: a converged reference, written as PREFIX_u.txt
//       and PREFIX_v.txt.
//   bench_cfd compare --re R --u FILE --v FILE --ref PREFIX
//       prints u_error,v_error against that reference, at Ghia's points.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "idem/cfd/solver.hpp"
#include "idem/core/parallel.hpp"
#include "idem/core/timer.hpp"

namespace {

using namespace idem;
using namespace idem::cfd;

struct Curve {
  std::vector<double> x, y;
};

// Ghia et al. (1982), Table I and II: {y, u} and {x, v} at Re 100 (columns 1, 4) or 1000 (2, 5).
std::pair<Curve, Curve> ghia(double re) {
  std::ifstream in(std::string(IDEM_SOURCE_DIR) + "/tests/data/ghia1982_cavity.csv");
  if (!in) {
    std::fprintf(stderr, "bench_cfd: cannot read tests/data/ghia1982_cavity.csv\n");
    std::exit(2);
  }
  Curve u, v;
  std::string line;
  const bool low = re < 500;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    double c[6];
    char comma;
    std::stringstream ss(line);
    ss >> c[0] >> comma >> c[1] >> comma >> c[2] >> comma >> c[3] >> comma >> c[4] >> comma >> c[5];
    u.x.push_back(c[0]);
    u.y.push_back(low ? c[1] : c[2]);
    v.x.push_back(c[3]);
    v.y.push_back(low ? c[4] : c[5]);
  }
  return {u, v};
}

double interpolate(const Curve& c, double x) {
  for (std::size_t i = 1; i < c.x.size(); ++i)
    if (x <= c.x[i]) {
      const double t = (x - c.x[i - 1]) / (c.x[i] - c.x[i - 1]);
      return c.y[i - 1] + t * (c.y[i] - c.y[i - 1]);
    }
  return c.y.back();
}

// Max |centreline − Ghia| over Ghia's points; the centrelines get their wall values added.
std::pair<double, double> errors(double re, Curve u, Curve v) {
  u.x.insert(u.x.begin(), 0.0);
  u.y.insert(u.y.begin(), 0.0);
  u.x.push_back(1.0);
  u.y.push_back(1.0);
  v.x.insert(v.x.begin(), 0.0);
  v.y.insert(v.y.begin(), 0.0);
  v.x.push_back(1.0);
  v.y.push_back(0.0);
  const auto [gu, gv] = ghia(re);
  double eu = 0, ev = 0;
  for (std::size_t p = 0; p < gu.x.size(); ++p) eu = std::max(eu, std::fabs(interpolate(u, gu.x[p]) - gu.y[p]));
  for (std::size_t p = 0; p < gv.x.size(); ++p) ev = std::max(ev, std::fabs(interpolate(v, gv.x[p]) - gv.y[p]));
  return {eu, ev};
}

// Max |a − b| at the points of `at`, a and b interpolated there.
double max_difference(const Curve& a, const Curve& b, const Curve& at) {
  double e = 0;
  for (double x : at.x) e = std::max(e, std::fabs(interpolate(a, x) - interpolate(b, x)));
  return e;
}

// Adds the wall values to a centreline (u: 0 at z = 0, 1 at the lid; v: 0 at both walls).
Curve with_walls(Curve c, double hi) {
  c.x.insert(c.x.begin(), 0.0);
  c.y.insert(c.y.begin(), 0.0);
  c.x.push_back(1.0);
  c.y.push_back(hi);
  return c;
}

void write_curve(const std::string& path, const Curve& c) {
  std::ofstream out(path);
  out.precision(17);
  for (std::size_t i = 0; i < c.x.size(); ++i) out << c.x[i] << " " << c.y[i] << "\n";
}

Curve read_curve(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "bench_cfd: cannot read %s\n", path.c_str());
    std::exit(2);
  }
  Curve c;
  double a, b;
  while (in >> a >> b) {
    c.x.push_back(a);
    c.y.push_back(b);
  }
  return c;
}

std::map<std::string, std::string> flags(int argc, char** argv) {
  std::map<std::string, std::string> f;
  for (int i = 2; i + 1 < argc; i += 2) f[argv[i]] = argv[i + 1];
  return f;
}

double num(const std::map<std::string, std::string>& f, const std::string& key, double fallback) {
  auto it = f.find(key);
  return it == f.end() ? fallback : std::atof(it->second.c_str());
}

int cavity(const std::map<std::string, std::string>& f) {
  const double re = num(f, "--re", 100);
  const int n = static_cast<int>(num(f, "--n", 64));
  const int threads = set_thread_count(static_cast<int>(num(f, "--threads", 1)));
  const double tol = num(f, "--steady", 1e-5);
  const double t_end = num(f, "--t-end", 1e9);
  const long max_steps = static_cast<long>(num(f, "--steps", 1e12));
  FluidOptions o;
  o.density = 1.0;
  o.kinematic_viscosity = 1.0 / re;
  o.grid.cells = {n, 1, n};
  o.grid.hi = {1, 1.0 / n, 1};
  o.boundaries[face_index(1, 0)].type = o.boundaries[face_index(1, 1)].type = BoundaryType::kPeriodic;
  o.boundaries[face_index(2, 1)].velocity = {1, 0, 0};
  if (f.count("--planner")) o.fft_planner = f.at("--planner");
  o.cfl = num(f, "--cfl", o.cfl);
  o.diffusion_number = num(f, "--diffusion-number", o.diffusion_number);
  FluidSolver s(o);
  s.set_track_change(f.count("--steps") == 0);
  Timer timer;
  while (s.time() < t_end - 1e-12 && s.step_count() < max_steps) {
    const StepInfo info = s.step(std::min(s.stable_time_step(), t_end - s.time()));
    if (f.count("--steps") == 0 && s.step_count() > 10 && info.change_rate < tol) break;
  }
  const double wall = timer.seconds();
  Curve u, v;
  for (int k = 0; k < n; ++k) {
    u.x.push_back((k + 0.5) / n);
    u.y.push_back(s.velocity(0)(n / 2, 0, k));  // u-faces lie on x = 0.5
  }
  for (int i = 0; i < n; ++i) {
    v.x.push_back((i + 0.5) / n);
    v.y.push_back(s.velocity(2)(i, 0, n / 2));  // w-faces lie on z = 0.5
  }
  const auto [eu, ev] = errors(re, u, v);
  if (f.count("--save")) {
    write_curve(f.at("--save") + "_u.txt", u);
    write_curve(f.at("--save") + "_v.txt", v);
  }
  std::printf("idem,%g,%d,%d,%ld,%.6g,%.4f,%.4g,%.5f,%.5f,%.3g\n", re, n, threads, s.step_count(), s.time(), wall,
              static_cast<double>(n) * n * s.step_count() / wall, eu, ev, s.max_divergence() / n);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  const auto f = flags(argc, argv);
  if (mode == "cavity") return cavity(f);
  if (mode == "reference") {
    const double re = num(f, "--re", 100);
    const auto [gu, gv] = ghia(re);
    const std::string fine = f.at("--fine"), coarse = f.at("--coarse"), out = f.at("--out");
    for (int line = 0; line < 2; ++line) {
      const std::string tag = line == 0 ? "_u.txt" : "_v.txt";
      const Curve a = with_walls(read_curve(fine + tag), line == 0 ? 1.0 : 0.0);
      const Curve b = with_walls(read_curve(coarse + tag), line == 0 ? 1.0 : 0.0);
      const Curve& at = line == 0 ? gu : gv;
      std::vector<std::pair<double, double>> points;  // Ghia lists y downwards: sort by position
      for (double x : at.x) points.emplace_back(x, (4.0 * interpolate(a, x) - interpolate(b, x)) / 3.0);
      std::sort(points.begin(), points.end());
      Curve r;
      for (const auto& [x, y] : points) {
        r.x.push_back(x);
        r.y.push_back(y);
      }
      write_curve(out + tag, r);
    }
    return 0;
  }
  if (mode == "compare") {
    const double re = num(f, "--re", 100);
    const auto [gu, gv] = ghia(re);
    const std::string ref = f.at("--ref");
    const double eu = max_difference(with_walls(read_curve(f.at("--u")), 1.0), read_curve(ref + "_u.txt"), gu);
    const double ev = max_difference(with_walls(read_curve(f.at("--v")), 0.0), read_curve(ref + "_v.txt"), gv);
    std::printf("%.5f,%.5f\n", eu, ev);
    return 0;
  }
  if (mode == "ghia") {
    if (!f.count("--u") || !f.count("--v")) {
      std::fprintf(stderr, "bench_cfd ghia: --u FILE and --v FILE are needed\n");
      return 1;
    }
    const auto [eu, ev] = errors(num(f, "--re", 100), read_curve(f.at("--u")), read_curve(f.at("--v")));
    std::printf("%.5f,%.5f\n", eu, ev);
    return 0;
  }
  std::fprintf(stderr,
               "usage: bench_cfd cavity --re R --n N [--threads T] [--steady TOL] [--t-end T] [--steps S] "
               "[--planner estimate|measure] [--cfl C] [--diffusion-number D]\n"
               "       bench_cfd ghia --re R --u FILE --v FILE\n");
  return 1;
}
