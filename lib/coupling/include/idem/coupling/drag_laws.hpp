// Closed forms for one sphere settling in a viscous fluid, the references the coupling's
// validations and benchmarks compare against.
#pragma once

#include <cmath>

namespace idem::coupling {

// Schiller & Naumann (1933): C_d = 24/Re (1 + 0.15 Re^0.687), Re < 800 (Re > 0).
inline double schiller_naumann_cd(double re) { return 24 / re * (1 + 0.15 * std::pow(re, 0.687)); }

// Schiller & Naumann (1933), as above. The terminal velocity
// (m/s) of a sphere of diameter d (m) and density ratio ρ_s/ρ_f in an unbounded fluid of
// kinematic viscosity ν (m²/s) under gravity g (m/s²) balances (ρ_s − ρ_f) g π d³/6 =
// 3 π μ d U (1 + 0.15 Re^0.687); solved by Newton's method from the Stokes velocity.
inline double schiller_naumann_terminal(double d, double ratio, double nu, double g) {
  const double stokes = (ratio - 1) * g * d * d / (18 * nu);
  double u = stokes;
  for (int it = 0; it < 50; ++it) {
    const double re = std::fabs(u) * d / nu;
    const double f = u * (1 + 0.15 * std::pow(re, 0.687)) - stokes;
    const double df = 1 + 0.15 * 1.687 * std::pow(re, 0.687);
    u -= f / df;
  }
  return u;
}

// Haberman & Sayre (1958): a sphere on the axis of a tube of diameter D, λ = d/D, settles in
// the Stokes regime at U∞/K with
//   K = (1 − 0.75857 λ⁵) / (1 − 2.1050 λ + 2.0865 λ³ − 1.7068 λ⁵ + 0.72603 λ⁶).
inline double haberman_sayre(double lambda) {
  const double l3 = lambda * lambda * lambda, l5 = l3 * lambda * lambda, l6 = l5 * lambda;
  return (1 - 0.75857 * l5) / (1 - 2.1050 * lambda + 2.0865 * l3 - 1.7068 * l5 + 0.72603 * l6);
}

}  // namespace idem::coupling
