#include "idem/levelset/redistance.hpp"

#include <openvdb/openvdb.h>
#include <openvdb/tools/FastSweeping.h>
#include <openvdb/tools/SignedFloodFill.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"

namespace idem::levelset {

namespace {

// φ and its gradient by trilinear interpolation on the voxel grid (voxel units: node (x, y, z) at
// integer coordinates), clamped into the grid.
inline double trilinear_voxels(const Array3<float>& f, const double p[3], double g[3]) {
  const int nx = static_cast<int>(f.nx()), ny = static_cast<int>(f.ny()), nz = static_cast<int>(f.nz());
  const double x = std::clamp(p[0], 0.0, nx - 1.0), y = std::clamp(p[1], 0.0, ny - 1.0), z = std::clamp(p[2], 0.0, nz - 1.0);
  const int i = std::min(static_cast<int>(x), nx - 2), j = std::min(static_cast<int>(y), ny - 2),
            k = std::min(static_cast<int>(z), nz - 2);
  const double tx = x - i, ty = y - j, tz = z - k;
  const float* r00 = &f(k, j, i);
  const float* r10 = &f(k, j + 1, i);
  const float* r01 = &f(k + 1, j, i);
  const float* r11 = &f(k + 1, j + 1, i);
  const double c00 = r00[0] + tx * (r00[1] - r00[0]), c10 = r10[0] + tx * (r10[1] - r10[0]);
  const double c01 = r01[0] + tx * (r01[1] - r01[0]), c11 = r11[0] + tx * (r11[1] - r11[0]);
  const double c0 = c00 + ty * (c10 - c00), c1 = c01 + ty * (c11 - c01);
  g[0] = (1 - tz) * ((1 - ty) * (r00[1] - r00[0]) + ty * (r10[1] - r10[0])) +
         tz * ((1 - ty) * (r01[1] - r01[0]) + ty * (r11[1] - r11[0]));
  g[1] = (1 - tz) * (c10 - c00) + tz * (c11 - c01);
  g[2] = c1 - c0;
  return c0 + tz * (c1 - c0);
}

// The distance from voxel p to the zero level of the trilinear interpolant of f, by Newton
// projection along the gradient (x ← x − φ∇φ/|∇φ|², steps of at most one voxel); false when it
// does not reach the surface (a flat or saddle-shaped field), and the caller keeps its value.
inline bool distance_to_zero(const Array3<float>& f, int x, int y, int z, double& d) {
  double q[3] = {double(x), double(y), double(z)}, g[3];
  for (int it = 0; it < 24; ++it) {
    const double v = trilinear_voxels(f, q, g);
    if (std::fabs(v) < 1e-5) {
      d = std::sqrt((q[0] - x) * (q[0] - x) + (q[1] - y) * (q[1] - y) + (q[2] - z) * (q[2] - z));
      return true;
    }
    const double g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
    if (!(g2 > 1e-12)) return false;
    double step = v / g2;
    const double len = std::fabs(step) * std::sqrt(g2);
    if (len > 1.0) step /= len;
    for (int a = 0; a < 3; ++a) q[a] -= step * g[a];
  }
  return false;
}

}  // namespace

void redistance(Array3<float>& phi, double spacing, double exterior_band) {
  static std::once_flag init;
  std::call_once(init, [] { openvdb::initialize(); });
  if (!(spacing > 0) || !std::isfinite(spacing) || !(exterior_band > 0))
    throw NumericalError(cat("redistance: spacing ", spacing, ", band ", exterior_band));
  // OpenVDB works in voxels: φ is taken to voxel units here and back to the caller's at the end,
  // so that the result does not depend on the physical voxel size (and OpenVDB's transforms,
  // which refuse scales below ~14 µm in metres, are never asked for one).
  const double h = 1.0;
  const float to_voxels = static_cast<float>(1.0 / spacing);
  for (size_t i = 0; i < phi.size(); ++i) phi.data()[i] *= to_voxels;
  const int nz = static_cast<int>(phi.nz()), ny = static_cast<int>(phi.ny()), nx = static_cast<int>(phi.nx());
  bool negative = false, positive = false;
  float deepest = 0;
  for (size_t i = 0; i < phi.size(); ++i) {
    const float v = phi.data()[i];
    negative |= v < 0;
    positive |= v > 0;
    deepest = std::min(deepest, v);
  }
  if (!negative || !positive) throw NumericalError("redistance: the field has no zero level set");
  // Within `exterior_band` voxels of the surface on either side, φ becomes the distance to the
  // zero level of its own trilinear interpolant, found by Newton projection from each voxel; the
  // voxels are an OpenVDB level set's active band, flood-filled with ±background beyond it.
  const float background = static_cast<float>((exterior_band + 1) * h);
  const float inside = static_cast<float>(exterior_band);
  const Array3<float> source = phi;
  openvdb::FloatGrid::Ptr out = openvdb::FloatGrid::create(background);
  out->setTransform(openvdb::math::Transform::createLinearTransform(h));
  {
    auto acc = out->getAccessor();
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
          const float v = source(z, y, x);
          if (!(std::fabs(v) < inside)) continue;
          double d;
          const float w = distance_to_zero(source, x, y, z, d) ? static_cast<float>(v < 0 ? -d : d) : v;
          acc.setValueOn(openvdb::Coord(x, y, z), w);
        }
  }
  openvdb::tools::signedFloodFill(out->tree());
  const int dilation = static_cast<int>(std::ceil(-deepest / h - inside)) + 2;
  if (dilation > 0)
    out = openvdb::tools::dilateSdf(*out, dilation, openvdb::tools::NN_FACE_EDGE_VERTEX, 1,
                                    openvdb::tools::FastSweepingDomain::SWEEP_LESS_THAN_ISOVALUE);
  auto acc = out->getConstAccessor();
  const float ex = static_cast<float>(exterior_band * h);
  long changed = 0;
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        const openvdb::Coord c(x, y, z);
        const float v = acc.getValue(c);
        if (!std::isfinite(v)) throw NumericalError(cat("redistance: non-finite distance at voxel (", z, ", ", y, ", ", x, ")"));
        // Outside the exterior band the input is kept (it is beyond every use of φ there).
        if (!acc.isValueOn(c) && v > 0) continue;
        if (v >= ex) continue;
        phi(z, y, x) = v;
        ++changed;
      }
  if (changed == 0) throw NumericalError("redistance: the rebuilt level set is empty");
  const float to_caller = static_cast<float>(spacing);
  for (size_t i = 0; i < phi.size(); ++i) phi.data()[i] *= to_caller;
}

}  // namespace idem::levelset
