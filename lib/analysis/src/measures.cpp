#include "idem/analysis/measures.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "idem/core/check.hpp"

namespace idem::analysis {

Deposit connected_deposit(const std::vector<double>& x, const std::vector<double>& diameter, double max_gap,
                          double edge) {
  IDEM_ASSERT(x.size() == diameter.size());
  Deposit d;
  if (x.empty()) return d;
  // A sweep over the grains' extents [x − d/2, x + d/2] in order of their back: the interval
  // union grows while each next back is within max_gap of the reach so far.
  std::vector<size_t> order(x.size());
  std::iota(order.begin(), order.end(), size_t{0});
  auto back = [&](size_t i) { return x[i] - 0.5 * diameter[i]; };
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return back(a) < back(b) || (back(a) == back(b) && a < b);  // ties by index: deterministic
  });
  double reach = edge;  // the source column [.., edge] counts as occupied
  double front = -std::numeric_limits<double>::infinity();
  size_t k = 0;
  for (; k < order.size(); ++k) {
    const size_t i = order[k];
    if (back(i) - reach > max_gap && k > 0) break;
    reach = std::max(reach, x[i] + 0.5 * diameter[i]);
    front = std::max(front, x[i] + 0.5 * diameter[i]);
    d.grains.push_back(i);
  }
  d.front = front;
  d.detached = order.size() - k;
  return d;
}

double initial_edge(const RunData& run) {
  double edge = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < run.grains(); ++i) edge = std::max(edge, run.x(0, i)[0] + 0.5 * run.grain_diameter[i]);
  return edge;
}

EnergySeries normalised_energy(const RunData& run) {
  EnergySeries e;
  const double d = run.mean_diameter, g = run.g(), m = run.mean_mass();
  const double t_unit = g > 0 ? std::sqrt(d / g) : kNaN;
  const double e_unit = g > 0 ? m * g * d : kNaN;
  const size_t n = run.energy_time.size();
  e.t_star.resize(n);
  e.ex_star.resize(n);
  e.ez_star.resize(n);
  for (size_t k = 0; k < n; ++k) {
    e.t_star[k] = run.energy_time[k] / t_unit;
    e.ex_star[k] = run.kinetic_energy_x[k] / e_unit;
    e.ez_star[k] = run.kinetic_energy_z[k] / e_unit;
  }
  return e;
}

RunSummary summarize(const RunData& run, const DepositRule& rule) {
  RunSummary s;
  s.name = run.name;
  s.condition = run.condition;
  s.group = run.condition;
  s.morphology = run.morphology;
  s.mean_sphericity = run.mean_sphericity;
  s.mean_sphericity_wadell = run.mean_sphericity_wadell;
  s.mean_roundness = run.mean_roundness;
  s.friction = run.friction;
  s.mean_diameter = run.mean_diameter;
  s.mean_mass = run.mean_mass();
  s.g = run.g();
  s.end_time = run.end_time();
  s.grains = run.grains();
  s.frames = run.frames();
  const size_t n = run.grains(), last = run.frames() - 1;
  const double d = run.mean_diameter;

  double dx = 0, dz = 0;
  std::vector<double> x_final(n);
  for (size_t i = 0; i < n; ++i) {
    dx += run.x(last, i)[0] - run.x(0, i)[0];
    dz += run.x(0, i)[2] - run.x(last, i)[2];
    x_final[i] = run.x(last, i)[0];
  }
  s.x_disp = dx / n / d;
  s.z_disp = dz / n / d;

  s.edge = initial_edge(run);
  const Deposit dep = connected_deposit(x_final, run.grain_diameter, rule.max_gap * d, s.edge);
  s.front = dep.front;
  s.runout = (s.front - s.edge) / d;
  s.deposit_grains = dep.grains.size();
  s.detached_grains = dep.detached;
  for (size_t i : dep.grains) {
    const Vec3& v = run.v(last, i);
    if (std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) > rule.rest_speed) ++s.moving_grains;
  }

  const EnergySeries e = normalised_energy(run);
  if (!e.t_star.empty()) {
    const auto ix = std::max_element(e.ex_star.begin(), e.ex_star.end()) - e.ex_star.begin();
    const auto iz = std::max_element(e.ez_star.begin(), e.ez_star.end()) - e.ez_star.begin();
    s.ex_max = e.ex_star[ix];
    s.t_ex_max = e.t_star[ix];
    s.ez_max = e.ez_star[iz];
    s.t_ez_max = e.t_star[iz];
    // The last sample above the threshold; E_x has lasted until the sample after it.
    const double threshold = kExEndFraction * s.ex_max;
    size_t last_above = static_cast<size_t>(ix);
    for (size_t i = static_cast<size_t>(ix); i < e.ex_star.size(); ++i)
      if (e.ex_star[i] >= threshold) last_above = i;
    if (last_above + 1 < e.t_star.size() && s.ex_max > 0) s.t_ex_end = e.t_star[last_above + 1];
  }
  return s;
}

std::vector<size_t> decimate(size_t n, size_t max_rows) {
  std::vector<size_t> out;
  if (n == 0) return out;
  if (max_rows < 2) max_rows = 2;
  // Rows 0, k, ..., plus the last: ceil((n-1)/k) + 1 <= max_rows.
  const size_t k = n <= max_rows ? 1 : (n - 1 + (max_rows - 1) - 1) / (max_rows - 1);
  for (size_t i = 0; i < n; i += k) out.push_back(i);
  if (out.back() != n - 1) out.push_back(n - 1);
  return out;
}

}  // namespace idem::analysis
