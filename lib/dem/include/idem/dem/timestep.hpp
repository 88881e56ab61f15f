// The stable time step of the DEM from its stiffest contact.
//
// A contact of n_c nodes of stiffness k on the lightest grain behaves as a spring of
// k_eff = 2·n_c·k (both grains' nodes are tested, so a symmetric contact counts twice). With the
// contact at lever arm r (the bounding radius) from the centre of mass, the stiffest mode has
//   ω² = k_eff (1/m + r²/I_min),
// and leapfrog is stable for Δt < Δt_c = 2/ω. The automatic step is safety·Δt_c; the default
// safety 0.25 (simulate.safety) resolves the contact period 2π/ω with about 12.6 steps, the
// usual DEM margin: leapfrog's energy error per contact is then O((ωΔt)²/24) ≈ 1 %, bounded.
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
