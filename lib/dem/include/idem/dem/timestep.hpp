// The stable time step of the DEM from its stiffest contact.
//
// A contact of n_c nodes of stiffness k on the lightest grain behaves as a spring of
// k_eff = 2·n_c·k (both grains' nodes are tested, so a symmetric contact counts twice). With the
// contact at lever arm r (the bounding radius) from the centre of mass, the stiffest mode has
//   ω² = k_eff (1/m + r²/I_min),
// and leapfrog is stable for Δt < Δt_c = 2/ω. The automatic step is safety·Δt_c. The default
// safety 0.5 (simulate.safety) resolves the period 2π/ω of that assumed contact with about 6.3
// steps (leapfrog's energy error per contact O((ωΔt)²/24) ≈ 4 %, bounded); the contacts of a
// collapsing column have fewer nodes (about 1.3 per side in the 288-grain column), so their
// period is some 1.7 times longer. The default is set by a convergence study against the
// experiment's own noise (bench/dem_step_convergence.sh): at 0.5 the column's x_disp, runout and
// peak E_x move from those at 0.25 by less than another seed or a halved step moves them; at
// 1.0 x_disp is biased low (−3 % to −4 %, five of five pairs). An undamped elastic head-on
// collision of two level-set spheres keeps its kinetic energy within 0.3–0.6 % at steps of
// 0.275–0.6 of the critical one (0.60 % at 0.5; tests/unit/dem/test_dynamics.cpp).
#pragma once

#include <string>

#include "idem/dem/system.hpp"

namespace idem::dem {

struct TimeStep {
  double critical = 0;  // s, 2/ω_max
  double chosen = 0;    // s, safety × critical
  int limiting_grain = -1;
  std::string reason;   // what sets it, for the log
};

TimeStep stable_time_step(const System& system, double expected_contact_nodes, double safety);

}  // namespace idem::dem
