// What a collapse run measures (paper §3, figs. 10-12), in the paper's units: lengths in mean
// diameters d, time in √(d/g), energies in m·g·d (m the mean grain mass, g = |gravity|).
//
// Definitions (frame 0 is the initial state, the last frame the final one):
//   x_disp = mean over grains of (x_final − x_0) / d        > 0 when the grains spread towards +x
//   z_disp = mean over grains of (z_0 − z_final) / d        > 0 when the column falls (a drop)
//   runout = (front − edge) / d, where a grain's extent along x is taken as that of its
//     equivalent sphere, [x − d_i/2, x + d_i/2] (d_i its equivalent diameter), and
//     edge   = the initial front of the column: the largest x_0 + d_i/2 (the same measure as the
//              front, so a column that has not moved has runout 0 whatever the gate's clearance);
//     front  = the largest x_final + d_i/2 over the grains of the connected deposit;
//     connected deposit: the column's footprint (x ≤ edge) counts as occupied; the grains are
//              swept in order of their back (x_final − d_i/2), and each joins while the free gap
//              between its back and the reach of the deposit so far (the edge, or the furthest
//              front of the grains already in) is at most max_gap·d. The first wider gap ends the
//              deposit; every grain beyond it is detached (a lone grain bouncing ahead of the pile
//              does not count, however far it flies).
//   E_x, E_z = mean over grains of m_i v_x²/2, m_i v_z²/2 (eq. 37), / (m g d); t* = t / √(d/g);
//   ex_max, ez_max = their largest values over the run (fig. 12 II), from every stored sample.
//   t_ex_end = how long E_x lasts: the first t* after the peak from which E_x stays below
//     ex_end_fraction (1 %) of ex_max to the end of the run; NaN when it is still above at the
//     end (the paper: dry back to zero near t* ≈ 25, wet near t* ≈ 50).
#pragma once

#include <string>
#include <vector>

#include "idem/analysis/run_data.hpp"

namespace idem::analysis {

struct DepositRule {
  double max_gap = 0.5;      // largest free gap along x inside the deposit, in mean diameters d
  double rest_speed = 1e-3;  // m/s: deposit grains faster than this at the last frame are "moving"
};

struct Deposit {
  std::vector<size_t> grains;  // indices of the grains in the connected deposit
  double front = 0;            // m, largest x + d_i/2 over them
  size_t detached = 0;         // grains beyond the first gap wider than the rule allows
};

// The connected deposit of grains at `x` (m) with diameters `diameter` (m); `max_gap` and the
// initial `edge` in m (rule above).
Deposit connected_deposit(const std::vector<double>& x, const std::vector<double>& diameter, double max_gap,
                          double edge);

// The initial front of the column (m): the largest x_0 + d_i/2 at the first frame.
double initial_edge(const RunData& run);

struct RunSummary {
  std::string name, condition;
  // analyze.keys: the run's value of each key, and its group (the condition, then key=value for
  // each key: the runs that share one fit, one dry-wet pairing and one series in the figures).
  std::vector<std::string> key_values;
  std::string group;
  int morphology = 0;
  double mean_sphericity = kNaN, mean_sphericity_wadell = kNaN, mean_roundness = kNaN, friction = kNaN;
  double mean_diameter = kNaN;  // m (d)
  double mean_mass = kNaN;      // kg (m)
  double g = kNaN;              // m/s²
  double end_time = 0;          // s, time of the last frame
  size_t grains = 0, frames = 0;
  double x_disp = kNaN, z_disp = kNaN, runout = kNaN;  // in d (definitions above)
  double edge = kNaN, front = kNaN;                    // m
  size_t deposit_grains = 0, detached_grains = 0;
  size_t moving_grains = 0;  // deposit grains faster than rest_speed at the last frame
  double ex_max = kNaN, ez_max = kNaN;        // in m g d
  double t_ex_max = kNaN, t_ez_max = kNaN;    // in √(d/g)
  double t_ex_end = kNaN;                     // in √(d/g)
};

inline constexpr double kExEndFraction = 0.01;  // E_x "back to zero": below this fraction of its peak

RunSummary summarize(const RunData& run, const DepositRule& rule = {});

// The mean kinetic energies per grain in the paper's units.
struct EnergySeries {
  std::vector<double> t_star;   // t / √(d/g)
  std::vector<double> ex_star;  // E_x / (m g d)
  std::vector<double> ez_star;  // E_z / (m g d)
};
// NaN everywhere when the run has no gravity (the units need g).
EnergySeries normalised_energy(const RunData& run);

// Indices 0, k, 2k, … of `n` samples, with k the smallest step that keeps at most `max_rows`
// rows, and the last sample always included.
std::vector<size_t> decimate(size_t n, size_t max_rows);

}  // namespace idem::analysis
