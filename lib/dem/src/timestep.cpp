#include "idem/dem/timestep.hpp"

#include <cmath>
#include <limits>

#include "idem/core/strings.hpp"

namespace idem::dem {

TimeStep stable_time_step(const System& sys, double nc, double safety) {
  TimeStep t;
  double worst = 0;
  for (size_t i = 0; i < sys.grains.size(); ++i) {
    const Grain& g = sys.grains[i];
    if (g.fixed) continue;
    const Shape& s = sys.shapes[g.shape];
    double k = sys.material.normal_stiffness;
    if (sys.material.law == ContactLaw::kTraction) {
      double amax = 0;
      for (double a : s.node_area) amax = std::max(amax, a);
      k = sys.material.normal_stiffness_per_area * amax;
    }
    const double keff = 2.0 * nc * k;
    const double r = s.bounding_radius();
    const double w2 = keff * (1.0 / g.mass + r * r / g.inertia.minCoeff());
    if (w2 > worst) {
      worst = w2;
      t.limiting_grain = static_cast<int>(i);
    }
  }
  if (worst <= 0) {
    t.critical = std::numeric_limits<double>::infinity();
    t.chosen = t.critical;
    t.reason = "no movable grains";
    return t;
  }
  t.critical = 2.0 / std::sqrt(worst);
  t.chosen = safety * t.critical;
  t.reason = cat("grain ", t.limiting_grain, " (mass ", sys.grains[t.limiting_grain].mass, " kg) with ", nc,
                 " contact nodes on each side");
  return t;
}

}  // namespace idem::dem
