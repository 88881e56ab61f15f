// The lid-driven cavity against Ghia, Ghia & Shin (1982), J. Comput. Phys. 48:387: shared by the
// default and the slow cavity tests.
#pragma once

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "idem/cfd/solver.hpp"

namespace cavity_test {

struct Ghia {
  std::vector<double> y, u100, u1000, x, v100, v1000;
};

// The table in tests/data (Ghia's Tables I and II); std::runtime_error, which fails the test, when
// it is missing or short: without it every comparison would pass against nothing.
inline Ghia load_ghia() {
  const std::string path = std::string(IDEM_SOURCE_DIR) + "/tests/data/ghia1982_cavity.csv";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  Ghia g;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    double c[6];
    char comma;
    ss >> c[0] >> comma >> c[1] >> comma >> c[2] >> comma >> c[3] >> comma >> c[4] >> comma >> c[5];
    g.y.push_back(c[0]);
    g.u100.push_back(c[1]);
    g.u1000.push_back(c[2]);
    g.x.push_back(c[3]);
    g.v100.push_back(c[4]);
    g.v1000.push_back(c[5]);
  }
  if (g.y.size() < 17) throw std::runtime_error(path + ": " + std::to_string(g.y.size()) + " rows, expected Ghia's 17");
  return g;
}

// Piecewise-linear interpolation of (xs, ys) (increasing xs) at x.
inline double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  for (std::size_t i = 1; i < xs.size(); ++i)
    if (x <= xs[i]) {
      const double t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
      return ys[i - 1] + t * (ys[i] - ys[i - 1]);
    }
  return ys.back();
}

struct Result {
  double u_error = 0, v_error = 0;  // m/s, max over Ghia's points
  double time = 0;                  // s, simulated
  long steps = 0;
  double change_rate = 0;           // m/s², at the end
};

// Runs the unit cavity (lid 1 m/s along x at z = 1, ν = 1/re) on n² cells until max|∂u/∂t|
// < tolerance or t = t_max, and compares the centrelines with Ghia's: u (along x) on the
// vertical line x = 0.5, where the staggered grid has u-faces, and w (Ghia's v) on the
// horizontal line z = 0.5, where it has w-faces; linear interpolation between face values and
// the wall values.
inline Result run(int n, double re, double tolerance, double t_max) {
  using namespace idem::cfd;
  FluidOptions o;
  o.density = 1.0;
  o.kinematic_viscosity = 1.0 / re;
  o.grid.cells = {n, 1, n};
  o.grid.lo = {0, 0, 0};
  o.grid.hi = {1, 1.0 / n, 1};
  o.boundaries[face_index(1, 0)].type = o.boundaries[face_index(1, 1)].type = BoundaryType::kPeriodic;
  o.boundaries[face_index(2, 1)].velocity = {1, 0, 0};
  FluidSolver s(o);
  s.set_track_change(true);
  Result r;
  while (s.time() < t_max) {
    const StepInfo info = s.step(s.stable_time_step());
    r.change_rate = info.change_rate;
    if (s.step_count() > 10 && info.change_rate < tolerance) break;
  }
  r.time = s.time();
  r.steps = s.step_count();
  const Grid& g = s.grid();
  std::vector<double> z{0.0}, u{0.0}, x{0.0}, w{0.0};
  for (int k = 0; k < n; ++k) {
    z.push_back(g.cell_centre(0, 0, k)[2]);
    u.push_back(s.velocity(0)(n / 2, 0, k));
  }
  z.push_back(1.0);
  u.push_back(1.0);
  for (int i = 0; i < n; ++i) {
    x.push_back(g.cell_centre(i, 0, 0)[0]);
    w.push_back(s.velocity(2)(i, 0, n / 2));
  }
  x.push_back(1.0);
  w.push_back(0.0);
  const Ghia ref = load_ghia();
  const bool low = re < 500;
  for (std::size_t p = 0; p < ref.y.size(); ++p) {
    r.u_error = std::max(r.u_error, std::fabs(interpolate(z, u, ref.y[p]) - (low ? ref.u100[p] : ref.u1000[p])));
    r.v_error = std::max(r.v_error, std::fabs(interpolate(x, w, ref.x[p]) - (low ? ref.v100[p] : ref.v1000[p])));
  }
  return r;
}

}  // namespace cavity_test
