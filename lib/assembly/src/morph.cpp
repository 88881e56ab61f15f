#include "idem/assembly/morph.hpp"

#include <cmath>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"

namespace idem::assembly {

levelset::GrainShape morph_toward_sphere(const levelset::GrainShape& g, double t, levelset::ShapeOptions options) {
  if (!(t >= 0 && t <= 1)) throw NumericalError(cat("morph_toward_sphere: blend ", t, " is outside [0, 1]"));
  const double R = std::cbrt(3.0 * g.volume / (4.0 * M_PI));
  const double h = g.phi.spacing();
  const Eigen::Vector3d lo = g.phi.lower().cwiseMin(Eigen::Vector3d::Constant(-R - 3 * h));
  const Eigen::Vector3d hi = g.phi.upper().cwiseMax(Eigen::Vector3d::Constant(R + 3 * h));
  std::array<size_t, 3> n;  // x, y, z
  for (int a = 0; a < 3; ++a) n[a] = static_cast<size_t>(std::ceil((hi[a] - lo[a]) / h));
  Array3<std::uint8_t> mask(n[2], n[1], n[0], 0);
  std::uint64_t inside = 0;
  for (size_t z = 0; z < n[2]; ++z)
    for (size_t y = 0; y < n[1]; ++y)
      for (size_t x = 0; x < n[0]; ++x) {
        const Eigen::Vector3d p = lo + h * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5);
        const double phi = (1 - t) * g.phi.value(p) + t * (p.norm() - R);
        if (phi < 0) {
          mask(z, y, x) = 1;
          ++inside;
        }
      }
  if (inside == 0) throw NumericalError(cat("morph_toward_sphere: blend ", t, " leaves an empty shape"));
  options.target_volume = g.volume;
  options.preserve_volume = true;
  return levelset::build_shape(mask, {h, h, h}, options, lo);
}

}  // namespace idem::assembly
